"""The domain stays pure: knowledge, dialog, play and the question kinds import no I/O,
clock or global randomness, and touch no file and no import machinery: what they need from
a file (the learned policy's numbers) the edge reads and hands in."""

import ast
from pathlib import Path

import pytest

FORBIDDEN = {
    "sqlalchemy",
    "zenoh",
    "pybullet",
    "cv2",
    "time",
    "uuid",
    "random",
    "datetime",
    "os",
    "socket",
    # files and loading code by name
    "importlib",
    "pathlib",
    "io",
    "sys",
    "shutil",
    "glob",
    "fnmatch",
    "tempfile",
    "fileinput",
    "mmap",
    "pickle",
    "shelve",
    "sqlite3",
    "subprocess",
    "builtins",
    "runpy",
    "pkgutil",
    "zipimport",
}
#: Builtins that read or write a file or the terminal, or run code by name.
FORBIDDEN_CALLS = {"open", "__import__", "exec", "eval", "compile", "input", "print", "breakpoint"}
#: Methods that read or write a file, whatever object they are called on.
FORBIDDEN_METHODS = {"read_text", "write_text", "read_bytes", "write_bytes", "open", "joinpath"}
ROOT = Path(__file__).resolve().parents[2]
PURE = ("knowledge", "dialog", "play", "kinds")


def _imports(tree: ast.AST) -> set[str]:
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names |= {alias.name.split(".")[0] for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module.split(".")[0])
    return names


def _calls(tree: ast.AST) -> set[str]:
    """The forbidden builtins and file methods a module calls, anywhere in it."""
    called: set[str] = set()
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        if isinstance(node.func, ast.Name) and node.func.id in FORBIDDEN_CALLS:
            called.add(f"{node.func.id}()")
        elif isinstance(node.func, ast.Attribute) and node.func.attr in FORBIDDEN_METHODS:
            called.add(f".{node.func.attr}()")
    return called


def _pure_files() -> list[Path]:
    return [path for folder in PURE for path in sorted((ROOT / "service" / folder).rglob("*.py"))]


def test_domain_modules_import_nothing_impure() -> None:
    files = _pure_files()
    assert len(files) > 20
    for path in files:
        bad = _imports(ast.parse(path.read_text())) & FORBIDDEN
        assert not bad, f"{path.relative_to(ROOT)} imports {sorted(bad)}"


def test_domain_modules_open_no_file_and_load_no_code() -> None:
    for path in _pure_files():
        bad = _calls(ast.parse(path.read_text()))
        assert not bad, f"{path.relative_to(ROOT)} calls {sorted(bad)}"


@pytest.mark.parametrize(
    ("source", "found"),
    [
        ("import importlib.resources", "imports"),
        ("def f():\n    from pathlib import Path", "imports"),
        ("def f(p):\n    return open(p).read()", "open()"),
        ("def f(p):\n    return p.read_text()", ".read_text()"),
        ("def f(n):\n    return __import__(n)", "__import__()"),
    ],
)
def test_the_purity_checks_see_what_they_forbid(source: str, found: str) -> None:
    tree = ast.parse(source)
    assert (found == "imports" and _imports(tree) & FORBIDDEN) or found in _calls(tree)


def _showme_imports(path: Path) -> set[str]:
    """Every `showme.X.Y` module a file imports, at the top or inside a function."""
    tree = ast.parse(path.read_text())
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names |= {alias.name for alias in node.names if alias.name.startswith("showme.")}
        elif isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("showme."):
            names.add(node.module)
    return names


@pytest.mark.slow
def test_service_never_imports_robotd_or_clients() -> None:
    """The true rules live only with the simulated teacher, and the robot only behind its
    port: nothing in service/ may reach either, not even inside a function."""
    files = sorted((ROOT / "service").rglob("*.py"))
    assert len(files) > 20
    for path in files:
        reached = {
            name
            for name in _showme_imports(path)
            if name.startswith(("showme.robotd", "showme.clients"))
        }
        assert not reached, f"{path.relative_to(ROOT)} imports {sorted(reached)}"
        assert "import_module" not in path.read_text(), f"{path.relative_to(ROOT)} loads by name"


def test_schema_imports_only_pydantic_and_itself() -> None:
    for path in sorted((ROOT / "schema").glob("*.py")):
        outside = {name for name in _showme_imports(path) if not name.startswith("showme.schema")}
        assert not outside, f"{path.relative_to(ROOT)} imports {sorted(outside)}"


def test_robotd_loads_its_modules_by_plain_imports() -> None:
    for path in sorted((ROOT / "robotd").glob("*.py")):
        assert "import_module" not in path.read_text(), f"{path.relative_to(ROOT)} loads by name"
        reached = {
            n for n in _showme_imports(path) if n.startswith(("showme.service", "showme.clients"))
        }
        assert not reached, f"{path.relative_to(ROOT)} imports {sorted(reached)}"

"""The domain stays pure: knowledge, dialog, play and the question kinds import no I/O, clock or
global randomness."""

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
}
ROOT = Path(__file__).resolve().parents[2]


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names |= {alias.name.split(".")[0] for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module.split(".")[0])
    return names


def test_domain_modules_import_nothing_impure() -> None:
    files = [
        path
        for folder in ("knowledge", "dialog", "play", "kinds")
        for path in sorted((ROOT / "service" / folder).glob("*.py"))
    ]
    assert files
    for path in files:
        bad = _imports(path) & FORBIDDEN
        assert not bad, f"{path.relative_to(ROOT)} imports {sorted(bad)}"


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

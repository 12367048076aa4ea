"""The domain stays pure: knowledge and dialog import no I/O, clock or global randomness."""

import ast
from pathlib import Path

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
    files = sorted((ROOT / "service" / "knowledge").glob("*.py")) + sorted(
        (ROOT / "service" / "dialog").glob("*.py")
    )
    assert files
    for path in files:
        bad = _imports(path) & FORBIDDEN
        assert not bad, f"{path.relative_to(ROOT)} imports {sorted(bad)}"


def test_true_rules_live_only_with_the_teacher() -> None:
    for path in (ROOT / "service").rglob("*.py"):
        assert "clients" not in _imports(path) and "showme.clients" not in path.read_text(), path

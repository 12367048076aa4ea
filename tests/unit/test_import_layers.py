"""No two folders import each other, not even through a third, not even inside a function.

A folder is a package of the distribution (`pyproject.toml`'s `package-dir`: `schema/`,
`service/dialog/`, `clients/simulated/`, `robotd/`, ...). Every import of every module is
read with `ast`, lazy (function-level) ones included, since a lazy import is a dependency
all the same: it only hides the cycle until the function runs. The folders must form a
layering (a graph without cycles), so each can be read, tested and moved knowing only
the ones below it.
"""

from __future__ import annotations

import ast
import tomllib
from collections.abc import Iterator
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
#: Import name of each package -> its folder, as the distribution installs them.
PACKAGES: dict[str, str] = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"][
    "setuptools"
]["package-dir"]
Edge = tuple[str, str, str]  # (from folder, to folder, "file:line")


def _folder_of(module: str) -> str | None:
    """The folder of the package that holds `module` (the longest package prefix)."""
    parts = module.split(".")
    for end in range(len(parts), 0, -1):
        folder = PACKAGES.get(".".join(parts[:end]))
        if folder is not None:
            return folder
    return None


def _module_of(path: Path) -> tuple[str, bool]:
    """A file's import name, and whether it is a package's `__init__`."""
    folder = path.parent.relative_to(ROOT).as_posix()
    package = next(name for name, f in PACKAGES.items() if f == folder)
    if path.name == "__init__.py":
        return package, True
    return f"{package}.{path.stem}", False


def _imported(path: Path) -> Iterator[tuple[str, int]]:
    """Every module a file imports (a `from X import y` of a subpackage names y's)."""
    module, is_package = _module_of(path)
    here = module if is_package else module.rpartition(".")[0]
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name, node.lineno
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = here.split(".")[: len(here.split(".")) - (node.level - 1)]
                base = ".".join([*anchor, *([base] if base else [])])
            for alias in node.names:
                sub = f"{base}.{alias.name}"
                yield (sub if sub in PACKAGES else base), node.lineno


def _sources() -> list[Path]:
    folders = {ROOT / f for f in PACKAGES.values()}
    return sorted(p for folder in folders for p in folder.glob("*.py"))


def folder_edges() -> list[Edge]:
    edges = set()
    for path in _sources():
        source = path.parent.relative_to(ROOT).as_posix()
        for module, line in _imported(path):
            target = _folder_of(module)
            if target is not None and target != source:
                edges.add((source, target, f"{path.relative_to(ROOT)}:{line}"))
    return sorted(edges)


def cycles(edges: list[Edge]) -> list[list[str]]:
    """The strongly connected groups of more than one folder (Tarjan's algorithm)."""
    graph: dict[str, set[str]] = {}
    for a, b, _ in edges:
        graph.setdefault(a, set()).add(b)
        graph.setdefault(b, set())
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for nxt in sorted(graph[node]):
            if nxt not in index:
                visit(nxt)
                low[node] = min(low[node], low[nxt])
            elif nxt in on_stack:
                low[node] = min(low[node], index[nxt])
        if low[node] == index[node]:
            group = []
            while True:
                top = stack.pop()
                on_stack.discard(top)
                group.append(top)
                if top == node:
                    break
            if len(group) > 1:
                found.append(sorted(group))

    for node in sorted(graph):
        if node not in index:
            visit(node)
    return found


def test_the_folders_import_each_other_in_layers_only() -> None:
    edges = folder_edges()
    assert len({a for a, _, _ in edges}) > 10  # the graph was read, not empty
    problems = []
    for group in cycles(edges):
        inside = sorted(f"{a} -> {b} ({where})" for a, b, where in edges if {a, b} <= set(group))
        problems.append(f"{' / '.join(group)}:\n  " + "\n  ".join(inside))
    assert not problems, "folders that import each other:\n" + "\n".join(problems)


def test_the_cycle_finder_finds_a_cycle_through_a_third_folder() -> None:
    edges = [("a", "b", ""), ("b", "c", ""), ("c", "a", ""), ("c", "d", "")]
    assert cycles(edges) == [["a", "b", "c"]]
    assert cycles(edges[1:]) == []


def test_a_lazy_import_is_an_edge() -> None:
    """`open_store` imports the migrations inside the function: that is an edge too."""
    edges = folder_edges()
    assert any(
        where.startswith("service/store/__init__.py") and b == "migrations" for _, b, where in edges
    ), "open_store's function-level import of the migrations was not seen"

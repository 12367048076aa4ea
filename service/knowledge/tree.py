"""Knowledge as a generalised extensive-form tree (the paper's Figures 2 and 4).

The root is the player to move. A rule believed to move anywhere becomes an abstract path
set: all paths of its shape, named once with how many concrete paths it stands for. What
no abstract set covers stays a specific path: the robot's cell actions with the other
player's turns as `?`. With order believed not to matter, a path may be played in any
legal order, and a branch counts them: under gravity a piece goes in only once the one
below it is there, so a vertical Connect Four line has one order and a row has 24.
"""

from __future__ import annotations

import itertools
from typing import Any

from showme.schema.game import GameSpec
from showme.service.kinds.registry import kinds
from showme.service.knowledge.beliefs import believed
from showme.service.knowledge.geometry import Pattern
from showme.service.knowledge.learner import LearnerState
from showme.service.knowledge.rules import Rule

_SHAPES = {(0, 1): "horizontal", (1, 0): "vertical", (1, 1): "diagonal", (1, -1): "anti-diagonal"}


def shape_of(cells: tuple[int, ...], cols: int) -> str:
    coords = sorted(divmod(c, cols) for c in cells)
    steps = {(b[0] - a[0], b[1] - a[1]) for a, b in itertools.pairwise(coords)}
    if len(steps) == 1:
        (step,) = steps
        if step in _SHAPES:
            return f"{_SHAPES[step]} line of {len(cells)}"
        if (-step[0], -step[1]) in _SHAPES:
            return f"{_SHAPES[(-step[0], -step[1])]} line of {len(cells)}"
    return f"shape of {len(cells)}"


def legal_orders(spec: GameSpec, cells: tuple[int, ...]) -> int:
    """How many orders of placing `cells` the game allows (the cells under them that are
    not part of the path are already filled)."""
    wanted = set(cells)

    def count(placed: frozenset[int]) -> int:
        if len(placed) == len(wanted):
            return 1
        total = 0
        for cell in sorted(wanted - placed):
            below = cell - spec.cols
            if spec.gravity and below in wanted and below not in placed:
                continue
            total += count(placed | {cell})
        return total

    return count(frozenset())


def _path(cells: tuple[int, ...]) -> list[int | str]:
    path: list[int | str] = []
    for cell in cells:
        if path:
            path.append("?")
        path.append(cell)
    return path


def _how(rule: Rule, member: Pattern, spec: GameSpec) -> str:
    """The move that makes `member` of the base, as the kinds name it (`Kind.how`)."""
    if member == rule.base:
        return "demonstrated"
    for kind in kinds():
        how = kind.how(rule.base, member, spec.rows, spec.cols)
        if how is not None:
            return how
    return "generalised"


def knowledge_tree(state: LearnerState) -> dict[str, Any]:
    spec = state.spec
    any_order = any(believed(r.belief("permute", "any_order")) for r in state.rules)
    branches: list[dict[str, Any]] = []
    abstract_cells: set[tuple[int, ...]] = set()
    for rule in state.rules:
        moves = rule.moves()
        if not (moves.translate_all or moves.offsets):
            continue
        # A placement is a set of cells: a line turned half round is the same line with
        # its pivot at the other end, one path on the board, not two.
        by_shape: dict[str, set[tuple[int, ...]]] = {}
        codes: dict[tuple[int, ...], dict[int, str]] = {}
        for member in rule.members(spec):
            by_shape.setdefault(shape_of(member.cells, spec.cols), set()).add(member.cells)
            codes.setdefault(member.cells, dict(member.pieces))
        for shape, members in sorted(by_shape.items()):
            abstract_cells.update(members)
            example = min(members)
            branches.append(
                {
                    "kind": "abstract",
                    "rule": rule.id,
                    "shape": shape,
                    "paths": len(members),
                    "example": _path(example),
                    "pieces": [codes[example][cell] for cell in example],
                    "order": "any" if any_order else "as shown",
                    "orders": legal_orders(spec, min(members)) if any_order else 1,
                }
            )
    for rule in state.rules:
        for member in sorted(rule.members(spec), key=lambda m: m.cells):
            if member.cells in abstract_cells:
                continue
            abstract_cells.add(member.cells)
            branches.append(
                {
                    "kind": "specific",
                    "rule": rule.id,
                    "shape": shape_of(member.cells, spec.cols),
                    "path": _path(member.cells),
                    "pieces": [dict(member.pieces)[cell] for cell in member.cells],
                    "via": _how(rule, member, spec),
                    "order": "any" if any_order else "as shown",
                    "orders": legal_orders(spec, member.cells) if any_order else 1,
                }
            )
    player = spec.players[0].name
    return {"root": {"to_move": player, "branches": branches}}


def tree_text(tree: dict[str, Any]) -> str:
    root = tree["root"]
    lines = [f"start: {root['to_move']} to move"]
    branches = root["branches"]
    for index, branch in enumerate(branches):
        joint = "└──" if index == len(branches) - 1 else "├──"
        n = branch.get("orders", 1)
        order = (
            ""
            if branch["order"] != "any"
            else f", any of {n} legal orders"
            if n > 1
            else ", its one legal order"
        )
        if branch["kind"] == "abstract":
            example = " ".join(str(s) for s in branch["example"])
            many = branch["paths"] > 1
            lines.append(
                f"{joint} [{'all ' if many else ''}{branch['paths']} path{'s' if many else ''}]"
                f" {'every' if many else 'the one'} {branch['shape']}"
                f" (rule {branch['rule']}{order}),"
                f" e.g. {example} -> win"
            )
        else:
            path = " ".join(str(s) for s in branch["path"])
            lines.append(
                f"{joint} [specific] {path} -> win  ({branch['shape']}, rule {branch['rule']},"
                f" {branch['via']}{order})"
            )
    return "\n".join(lines)

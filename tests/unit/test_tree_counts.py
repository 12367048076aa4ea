"""The learned tree counts each placement of a shape once: checked against a brute force
over the board's cells that knows nothing of rules, members or pivots."""

from __future__ import annotations

import itertools
from collections import Counter

import pytest

from showme.clients.evaluation.sessions import run_session
from showme.service.knowledge.tree import knowledge_tree

STEPS = {(0, 1): "horizontal", (1, 0): "vertical", (1, 1): "diagonal", (1, -1): "anti-diagonal"}


def lines_by_brute_force(rows: int, cols: int, length: int) -> Counter[str]:
    """Every set of `length` cells whose coordinates, sorted, go in one unit step."""
    found: Counter[str] = Counter()
    for cells in itertools.combinations(range(rows * cols), length):
        coords = sorted(divmod(c, cols) for c in cells)
        steps = {(b[0] - a[0], b[1] - a[1]) for a, b in itertools.pairwise(coords)}
        if len(steps) == 1 and (step := steps.pop()) in STEPS:
            found[f"{STEPS[step]} line of {length}"] += 1
    return found


@pytest.mark.parametrize(
    ("game", "length"), [("tictactoe", 3), ("tictactoe-4x4", 3), ("connect4", 4)]
)
def test_every_line_is_counted_once(game: str, length: int) -> None:
    result = run_session(game, "best", 0)
    state = result.state
    counted: Counter[str] = Counter()
    for branch in knowledge_tree(state)["root"]["branches"]:
        if branch["kind"] == "abstract":
            counted[branch["shape"]] += branch["paths"]
    assert counted == lines_by_brute_force(state.spec.rows, state.spec.cols, length)

"""The true win rules of every game. They live here, with the simulated teacher, and
nowhere in the service: the robot has to learn them.

A true minimal win pattern is written like a recognised one: (cell, piece spec) pairs with
`*` for any value, so the robot's knowledge can be scored against it symbolically.
"""

from __future__ import annotations

from collections.abc import Iterable
from functools import cache, lru_cache

from showme.schema.acts import Claim
from showme.schema.board import Board
from showme.schema.game import WILDCARD, GameSpec

Pattern = tuple[tuple[int, str], ...]

LINE_LENGTH = {"connect4": 4, "tictactoe": 3, "gobblet": 3, "quarto": 4}
_DIRECTIONS = ((0, 1), (1, 0), (1, 1), (1, -1))


@cache
def lines(rows: int, cols: int, length: int) -> tuple[tuple[int, ...], ...]:
    found = []
    for row in range(rows):
        for col in range(cols):
            for d_row, d_col in _DIRECTIONS:
                cells = [(row + i * d_row, col + i * d_col) for i in range(length)]
                if all(0 <= r < rows and 0 <= c < cols for r, c in cells):
                    found.append(tuple(sorted(r * cols + c for r, c in cells)))
    return tuple(sorted(found))


def game_lines(spec: GameSpec) -> tuple[tuple[int, ...], ...]:
    return lines(spec.rows, spec.cols, LINE_LENGTH[spec.name])


def _shares_feature(pieces: list[str]) -> bool:
    return any(len({p[i] for p in pieces}) == 1 for i in range(len(pieces[0])))


@lru_cache(maxsize=1 << 18)
def winning_lines(spec: GameSpec, board: Board, player: int) -> tuple[tuple[int, ...], ...]:
    tops = board.tops()
    found = []
    for line in game_lines(spec):
        pieces = [tops.get(cell) for cell in line]
        if any(p is None for p in pieces):
            continue
        present = [p for p in pieces if p is not None]
        if spec.owner_feature is None:
            if _shares_feature(present):
                found.append(line)
        elif all(spec.owner_of(p) == spec.player(player).owns for p in present):
            found.append(line)
    return tuple(found)


def is_win(spec: GameSpec, board: Board, player: int) -> bool:
    return bool(winning_lines(spec, board, player))


def claim_holds(spec: GameSpec, boards: Iterable[Board], claim: Claim, player: int) -> bool:
    wins = [is_win(spec, b, player) for b in boards]
    if claim == "all":
        return all(wins)
    if claim == "none":
        return not any(wins)
    return not all(wins)


@cache
def true_patterns(spec: GameSpec, player: int) -> tuple[Pattern, ...]:
    """Every true minimal win pattern for `player`, as cell/spec pairs."""
    found: list[Pattern] = []
    for line in game_lines(spec):
        if spec.owner_feature is None:
            for index, feature in enumerate(spec.features):
                for value in feature.values:
                    code = "".join(
                        value if i == index else WILDCARD for i in range(len(spec.features))
                    )
                    found.append(tuple((cell, code) for cell in line))
        else:
            owner = spec.player(player).owns or ""
            code = owner + WILDCARD * (len(spec.features) - 1)
            found.append(tuple((cell, code) for cell in line))
    return tuple(found)


def _at_least_as_general(general: str, specific: str) -> bool:
    return all(
        g == WILDCARD or (s != WILDCARD and g == s) for g, s in zip(general, specific, strict=True)
    )


def covers(robot: Pattern, true: Pattern) -> bool:
    """The robot's pattern accepts every instance of the true one."""
    if len(robot) != len(true) or [c for c, _ in robot] != [c for c, _ in true]:
        return False
    return all(_at_least_as_general(r, t) for (_, r), (_, t) in zip(robot, true, strict=True))


def covered_by(truth: Pattern, known: dict[tuple[int, ...], list[Pattern]]) -> bool:
    """`covers` over many known patterns, looking only at those on the same cells."""
    return any(covers(r, truth) for r in known.get(tuple(c for c, _ in truth), ()))


def by_cells(patterns: Iterable[Pattern]) -> dict[tuple[int, ...], list[Pattern]]:
    index: dict[tuple[int, ...], list[Pattern]] = {}
    for pattern in patterns:
        index.setdefault(tuple(c for c, _ in pattern), []).append(pattern)
    return index


def is_true_win(robot: Pattern, truths: dict[tuple[int, ...], list[Pattern]]) -> bool:
    """Every instance of the robot's pattern is a win: some true pattern lies inside it.
    `truths` is indexed by cells (`by_cells`); a pattern as large as the true ones needs
    only the entry on its own cells."""
    codes = dict(robot)
    cells = tuple(c for c, _ in robot)
    sizes = {len(key) for key in truths}
    candidates = (
        truths.get(cells, [])
        if sizes == {len(cells)}
        else [t for ts in truths.values() for t in ts]
    )
    return any(
        all(cell in codes and _at_least_as_general(t, codes[cell]) for cell, t in true)
        for true in candidates
    )

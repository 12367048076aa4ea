"""The properties of a game as facts of its true rules, judged on positions and play
sequences, never on the robot's own questions.

* order: every legal order of play that ends in a true win pattern (players alternating,
  pieces falling under gravity) reaches a win only with its last move, and does;
* quantity: taking any one piece of a true win away leaves no win;
* other_player: one more piece of the other player on any free cell leaves the win a win;
* longer: one more of the player's pieces making a line longer leaves it a win (None in
  games where no line can be made longer or pieces are shared).

Each fact is checked on a sample of true win patterns spread over the board, each set up
as a position of play (`positions`).
"""

from __future__ import annotations

import itertools
import random
from functools import cache

from showme.clients.simulated.positions import position_of_play
from showme.clients.simulated.rules import NOT, game_places, is_win, true_patterns
from showme.schema.board import Board
from showme.schema.game import WILDCARD, GameSpec

SAMPLE = 8


def _instance(spec: GameSpec, pattern: tuple[tuple[int, str], ...]) -> list[tuple[int, str]]:
    """Concrete pieces for a pattern: the first supply piece each constraint accepts."""
    used: dict[str, int] = {}
    pieces: list[tuple[int, str]] = []
    for cell, wanted in pattern:
        if wanted.startswith(NOT):
            continue
        code = next(
            c
            for c, n in spec.supply
            if used.get(c, 0) < n
            and all(w in (WILDCARD, v) for w, v in zip(wanted, c, strict=True))
            and not _repeats_other_feature(spec, wanted, c, [p for _, p in pieces])
        )
        used[code] = used.get(code, 0) + 1
        pieces.append((cell, code))
    return pieces


def _repeats_other_feature(spec: GameSpec, wanted: str, code: str, chosen: list[str]) -> bool:
    """With shared pieces, keep the features the pattern leaves free from all agreeing."""
    if spec.owner_feature is not None or not chosen:
        return False
    free = [i for i, w in enumerate(wanted) if w == WILDCARD]
    return len(chosen) == 1 and all(chosen[0][i] == code[i] for i in free)


@cache
def sample_positions(spec: GameSpec, player: int) -> tuple[tuple[Board, tuple[int, ...]], ...]:
    """Up to SAMPLE true wins spread over the list of all, each as a position of play."""
    patterns = true_patterns(spec, player)
    step = max(1, len(patterns) // SAMPLE)
    rng = random.Random(f"facts:{spec.name}")
    found = []
    for pattern in patterns[::step][:SAMPLE]:
        pieces = _instance(spec, pattern)
        board = position_of_play(spec, pieces, player, rng)
        if board is not None:
            found.append((board, tuple(sorted(c for c, _ in pieces))))
    return tuple(found)


def _without(board: Board, cell: int) -> Board:
    cells = list(board.cells)
    cells[cell] = cells[cell][:-1]
    return board.model_copy(update={"cells": tuple(cells)})


def _orders(spec: GameSpec, board: Board, cells: tuple[int, ...]) -> list[tuple[int, ...]]:
    """Legal orders of placing the win's own pieces last of all: under gravity a piece
    goes only where the one below it is already there."""
    legal = []
    for order in itertools.permutations(cells):
        placed: set[int] = set()
        ok = True
        for cell in order:
            below = cell - spec.cols
            if spec.gravity and below >= 0 and below in cells and below not in placed:
                ok = False
                break
            placed.add(cell)
        if ok:
            legal.append(order)
        if len(legal) >= 24:
            break
    return legal


def order_fact(spec: GameSpec, player: int) -> bool:
    """Any legal order ends in a win, and reaches none before its last move."""
    for board, cells in sample_positions(spec, player):
        rest = board
        for cell in cells:
            rest = _without(rest, cell)
        for order in _orders(spec, board, cells):
            position = rest
            for step, cell in enumerate(order):
                position = position.place(cell, board.top(cell) or "")
                if is_win(spec, position, player) != (step == len(order) - 1):
                    return False
    return True


def quantity_fact(spec: GameSpec, player: int) -> bool:
    """The number matters: no win survives losing one of its pieces."""
    return all(
        not is_win(spec, _without(board, cell), player)
        for board, cells in sample_positions(spec, player)
        for cell in cells
    )


def _free(spec: GameSpec, board: Board) -> list[int]:
    return [
        c
        for c in range(spec.cells)
        if not board.cells[c]
        and not (spec.gravity and c >= spec.cols and not board.cells[c - spec.cols])
    ]


def other_player_fact(spec: GameSpec, player: int) -> bool:
    """The other player's pieces elsewhere change nothing."""
    other = spec.opponent(player)
    for board, _ in sample_positions(spec, player):
        codes = [c for c, _ in spec.supply if other.owns is None or spec.owner_of(c) == other.owns]
        for cell in _free(spec, board):
            if not is_win(spec, board.place(cell, codes[0]), player):
                return False
    return True


def longer_fact(spec: GameSpec, player: int) -> bool | None:
    """A line made longer by one more of the player's pieces still wins (None: no line
    can be made longer, or no piece belongs to anyone)."""
    if spec.owner_feature is None:
        return None
    own = next(c for c, _ in spec.supply if spec.owner_of(c) == spec.player(player).owns)
    seen = 0
    for win, place in game_places(spec):
        if win.shape != "line":
            continue
        for end in place.ends:
            if end is None:
                continue
            pieces = [(c, own) for c in place.cells]
            board = position_of_play(spec, pieces, player, random.Random(end))
            if board is None or board.cells[end]:
                continue
            longer = board.place(end, own)
            if spec.gravity and end >= spec.cols and not board.cells[end - spec.cols]:
                continue
            seen += 1
            if not is_win(spec, longer, player):
                return False
        if seen >= SAMPLE:
            break
    return True if seen else None


@cache
def true_properties(spec: GameSpec, player: int) -> dict[str, bool | None]:
    return {
        "order": order_fact(spec, player),
        "quantity": quantity_fact(spec, player),
        "other_player": other_player_fact(spec, player),
        "longer": longer_fact(spec, player),
    }

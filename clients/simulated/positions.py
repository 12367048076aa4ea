"""A demonstration as a position of play: what a board looks like when a game really
ended with this win.

The pieces of the win stand where the teacher puts them; in a game with gravity the holes
under them are filled; then the other player's pieces (or the player's own) are added
until the move counts alternate as they do in play (the first player has one piece more
when they made the last move, as many when the second player did). Every piece added
must leave the shown win the only one on the board, for either side, by the true rules:
a board with a second win would teach the robot something nobody meant to show.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Sequence

from showme.clients.simulated.rules import held_cells, somebody_wins_through, winning_lines
from showme.schema.board import Board, board_problems
from showme.schema.game import GameSpec

Placement = tuple[int, str]


def _only_win(spec: GameSpec, board: Board, player: int, cells: tuple[int, ...]) -> bool:
    """Nothing but `cells` wins (a partial win still to be completed counts as none)."""
    mine = winning_lines(spec, board, player)
    if spec.owner_feature is None:  # shared pieces: a line is a win for whoever made it
        return set(mine) <= {cells}
    theirs = winning_lines(spec, board, spec.opponent(player).id)
    return set(mine) <= {cells} and not theirs


def _still_only_win(spec: GameSpec, cell: int, held: dict[str, int]) -> bool:
    """`_only_win` of a board that passed it before one more piece went on the empty
    `cell` (`held`: `held_cells` after it): that piece cannot be in the shown win, and it
    wins nothing anywhere but at a place through its cell (`rules.somebody_wins_through`),
    so the board is still the shown win alone when nobody wins there. The filler search
    asks this of every board it tries."""
    return not somebody_wins_through(spec, cell, held)


def _held_after(held: dict[str, int] | None, owner: str, cell: int) -> dict[str, int] | None:
    """`held_cells` once `owner`'s piece is on the empty `cell` (None: not read)."""
    return None if held is None else {**held, owner: held.get(owner, 0) | 1 << cell}


def _piece_of(spec: GameSpec, owner: str, like: str) -> str:
    """The owner's piece with the other features of `like` (Gobblet keeps the size)."""
    index = spec.feature_index(spec.owner_feature or "")
    return like[:index] + owner + like[index + 1 :]


def _supported(
    spec: GameSpec, board: Board, player: int, cells: tuple[int, ...], rng: random.Random
) -> Board | None:
    """Fill every hole under the pattern, each with the other player's disc or one's own,
    backtracking so that no filler completes a line of its own."""
    highest: dict[int, int] = {}  # column -> its highest cell of the pattern
    for cell in cells:
        column = cell % spec.cols
        highest[column] = max(cell, highest.get(column, -1))
    # Every empty cell with a cell of the pattern above it in its column, in cell order.
    holes = [
        c for c in range(spec.cells) if not board.cells[c] and c < highest.get(c % spec.cols, -1)
    ]
    own = spec.player(player).owns or ""
    other = spec.opponent(player).owns or ""
    like = board.top(cells[0]) or ""
    # Once the board is the shown win alone, each filler is judged where it stands.
    start = held_cells(spec, board) if holes and _only_win(spec, board, player, cells) else None

    # Handed itself (`again`): a closure that reads its own name is a cycle, left to the
    # cycle collector after every demonstration.
    def fill(
        again: Callable[..., Board | None], board: Board, index: int, held: dict[str, int] | None
    ) -> Board | None:
        if index == len(holes):
            return board
        for owner in (other, own) if rng.random() < 0.8 else (own, other):
            trial = board.place(holes[index], _piece_of(spec, owner, like))
            after = _held_after(held, owner, holes[index])
            if (
                _still_only_win(spec, holes[index], after)
                if after is not None
                else _only_win(spec, trial, player, cells)
            ):
                done = again(again, trial, index + 1, after)
                if done is not None:
                    return done
        return None

    return fill(fill, board, 0, start)


def _free_cells(spec: GameSpec, board: Board, cells: tuple[int, ...]) -> list[int]:
    """Where one more piece may go: empty, supported under gravity, never above the win
    (its last piece must have been the last move)."""
    found = []
    for cell in range(spec.cells):
        if board.cells[cell]:
            continue
        below = cell - spec.cols
        if spec.gravity and below >= 0 and not board.cells[below]:
            continue
        if spec.gravity and any(c in cells for c in range(cell % spec.cols, cell, spec.cols)):
            continue
        found.append(cell)
    return found


def _balanced(
    spec: GameSpec, board: Board, player: int, cells: tuple[int, ...], rng: random.Random
) -> Board | None:
    own = spec.player(player).owns or ""
    other = spec.opponent(player).owns or ""
    first = spec.players[0].id == player
    # As in `_supported`: once the board is the shown win alone, a piece is judged where it
    # stands (every free cell is empty); whether it is, is read before the first piece.
    held: dict[str, int] | None = None
    read = False
    for _ in range(spec.cells):
        counts = {own: 0, other: 0}
        used = board.piece_count()
        for piece, n in used.items():
            counts[spec.owner_of(piece) or ""] += n
        lead = counts[own] - counts[other]
        if lead == (1 if first else 0):
            return board
        owner = other if lead > (1 if first else 0) else own
        codes = [c for c, n in spec.supply if spec.owner_of(c) == owner and used[c] < n]
        options = [(cell, code) for cell in _free_cells(spec, board, cells) for code in codes]
        rng.shuffle(options)
        if not read:
            held = held_cells(spec, board) if _only_win(spec, board, player, cells) else None
            read = True
        for cell, code in options:
            trial = board.place(cell, code)
            after = _held_after(held, owner, cell)
            if (
                _still_only_win(spec, cell, after)
                if after is not None
                else _only_win(spec, trial, player, cells)
            ):
                board, held = trial, after
                break
        else:
            return None
    return None


def position_of_play(
    spec: GameSpec, pieces: Sequence[Placement], player: int, rng: random.Random
) -> Board | None:
    """The win as the last move of a game, or None when no such board can be found."""
    cells = tuple(sorted(c for c, _ in pieces))
    board: Board | None = Board.from_pieces(spec, pieces)
    if spec.owner_feature is None:
        return board if board is not None and _only_win(spec, board, player, cells) else None
    if board is not None and spec.gravity:
        board = _supported(spec, board, player, cells, rng)
    if board is not None:
        board = _balanced(spec, board, player, cells, rng)
    if (
        board is None
        or board_problems(spec, board)
        or cells not in winning_lines(spec, board, player)
    ):
        return None
    return board if _only_win(spec, board, player, cells) else None

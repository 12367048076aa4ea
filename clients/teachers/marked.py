"""What a person marked as the win of a demonstration, checked against what they placed:
whose win it is, and whatever in it a person may not have meant (a cell left out, a gap).
The terminal shows such a mark back and asks before the robot learns from it; a mark
taken silently taught "a horizontal line of 3" from four discs placed and three marked."""

from __future__ import annotations

from showme.schema.board import Board
from showme.schema.game import GameSpec


class MarkError(ValueError):
    """A mark no win can be: cells off the board or empty, pieces of both players."""


def winner(spec: GameSpec, board: Board, pattern: tuple[int, ...]) -> int:
    """The player whose win the marked cells are: the owner of their pieces (either
    player's win may be shown), the first player where pieces are shared (Quarto)."""
    tops = board.tops()
    off = [c for c in pattern if not 0 <= c < spec.cells]
    if off:
        raise MarkError(f"there is no cell {off[0]} (cells are 0 to {spec.cells - 1})")
    if not pattern or any(c not in tops for c in pattern):
        raise MarkError("those cells are empty" if pattern else "mark the cells that win")
    if spec.owner_feature is None:
        return spec.players[0].id
    owners = {spec.owner_of(tops[c]) for c in pattern}
    if len(owners) > 1:
        raise MarkError("the marked cells hold both players' pieces: a win is one player's")
    (owner,) = owners
    return next(p.id for p in spec.players if p.owns == owner)


def _connected(spec: GameSpec, cells: tuple[int, ...]) -> bool:
    """Whether the cells touch one another, side or corner, as the cells of a win do."""
    left, seen, todo = set(cells), set(), [cells[0]]
    while todo:
        cell = todo.pop()
        if cell in seen:
            continue
        seen.add(cell)
        row, col = divmod(cell, spec.cols)
        todo += [
            c
            for c in left
            if c not in seen and max(abs(c // spec.cols - row), abs(c % spec.cols - col)) == 1
        ]
    return seen == left


def doubts(spec: GameSpec, board: Board, pattern: tuple[int, ...], player: int) -> list[str]:
    """What about the mark a person may not have meant, in words; empty when nothing."""
    found = []
    owns = spec.player(player).owns
    if owns is not None:
        theirs = {c for c, piece in board.tops().items() if spec.owner_of(piece) == owns}
        if theirs != set(pattern):
            left_out = len(theirs - set(pattern))
            found.append(
                f"{spec.player(player).name} has {len(theirs)} pieces on the board and you "
                f"marked {len(pattern)} ({left_out} left out)"
            )
    if not _connected(spec, pattern):
        found.append("the marked cells do not touch one another (a gap?)")
    return found

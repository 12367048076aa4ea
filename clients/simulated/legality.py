"""Whether a move is legal, judged on the board as the teacher sees it, by code that shares
nothing with the robot's move generation (`service/play/position.py`) or its knowledge.

A move is a piece code put on a cell by a player. It is legal when the cell is on the
board, the piece is the player's (in Quarto: the piece the other player handed over),
the game still has one of it, the cell can take it (gravity: the lowest empty cell of its
column; stacking: only over a smaller piece; else: an empty cell), and the board after it
is physically valid (`board_problems`).
"""

from __future__ import annotations

from showme.schema.board import Board, board_problems
from showme.schema.game import GameSpec


def _cell_problem(spec: GameSpec, board: Board, cell: int, piece: str) -> str | None:
    stack = board.cells[cell]
    row, col = divmod(cell, spec.cols)
    if spec.gravity:
        if stack:
            return f"cell {cell} is taken"
        if row > 0 and not board.cells[cell - spec.cols]:
            return f"cell {cell} floats: column {col} is filled only below row {row - 1}"
        return None
    if not stack:
        return None
    if not spec.stacking:
        return f"cell {cell} is taken"
    size = spec.feature_index("size")
    if stack[-1][size] >= piece[size]:
        return f"cell {cell} holds a piece at least as large"
    return None


def move_problem(
    spec: GameSpec, board: Board, player: int, cell: int, piece: str, given: str | None = None
) -> str | None:
    """Why `player` may not put `piece` on `cell` (None: the move is legal)."""
    if not 0 <= cell < spec.cells:
        return f"cell {cell} is off the {spec.rows}x{spec.cols} board"
    if piece not in dict(spec.supply):
        return f"{piece!r} is no {spec.title} piece"
    if spec.owner_feature is not None and spec.owner_of(piece) != spec.player(player).owns:
        return f"{spec.describe_piece(piece)} is not {spec.player(player).name}'s"
    if spec.owner_feature is None and piece != given:
        return f"{spec.describe_piece(piece)} is not the piece handed over"
    if board.piece_count()[piece] >= spec.supply_of(piece):
        return f"no {spec.describe_piece(piece)} is left"
    problem = _cell_problem(spec, board, cell, piece)
    if problem:
        return problem
    problems = board_problems(spec, board.place(cell, piece))
    return problems[0] if problems else None


def can_move(spec: GameSpec, board: Board, player: int, given: str | None = None) -> bool:
    """Whether `player` has any legal move left (no: the game is drawn)."""
    pieces = [given] if spec.owner_feature is None else [code for code, _ in spec.supply]
    return any(
        move_problem(spec, board, player, cell, piece, given) is None
        for piece in pieces
        if piece is not None
        for cell in range(spec.cells)
    )


def give_problem(spec: GameSpec, board: Board, give: str | None) -> str | None:
    """Quarto: why `give` may not be handed over (None: it may, or there is none to give)."""
    if spec.owner_feature is not None:
        return None if give is None else "pieces are not handed over in " + spec.title
    left = [code for code, n in spec.supply if board.piece_count()[code] < n]
    if give is None:
        return "a piece must be handed over" if left else None
    if give not in left:
        return f"{give!r} is not a piece still to play"
    return None

"""Boards: a rows x cols matrix of cells, row 0 at the bottom.

A cell index is `row * cols + col`, so the paper's column win at 4, 11, 18, 25 is column
4, rows 0-3. Every cell holds a stack of piece codes, bottom first; only Gobblet ever
stacks more than one. Boards are values: every change returns a new board.
"""

from __future__ import annotations

import itertools
from collections import Counter
from collections.abc import Iterable, Iterator

from pydantic import BaseModel, ConfigDict, Field, model_validator

from showme.schema.built import built
from showme.schema.game import GameSpec

Cells = tuple[tuple[str, ...], ...]


class InvalidBoardError(ValueError):
    """A board that cannot stand on the real table: the message says why."""


PIECE_CODES = (
    "Piece codes, one character per feature in the game's feature order: connect4 'Y' "
    "(yellow, player 1) or 'R' (red, player 2); tictactoe 'X' (player 1) or 'O' (player 2); "
    "gobblet a colour 'B' (blue, player 1) or 'O' (orange, player 2) then a size '1' small, "
    "'2' medium, '3' large ('B3' is a large blue piece); quarto four characters, height 'T' "
    "tall or 'S' short, colour 'D' dark or 'L' light, shape 'R' round or 'Q' square, fill 'F' "
    "solid or 'H' hollow ('TDRF'), shared by both players; the variants (connect5, "
    "tictactoe-4x4, ...) as their family, gomoku 'B' (black, 1) or 'W' (white, 2); every "
    "game's features are in its spec (games/*.toml, `showme games`). A pattern generalised "
    "over a feature writes '*' in that feature's place."
)


class Board(BaseModel):
    """A rows x cols board. `cells` is flat: the cell at row r, column c is
    `cells[r * cols + c]`, row 0 at the bottom (in Connect Four where discs land first),
    column 0 on the left. Every cell is a stack of piece codes, bottom first: empty `[]`,
    one piece `["X"]`; only Gobblet stacks more than one."""

    model_config = ConfigDict(frozen=True)

    rows: int = Field(description="number of rows (connect4 6, tictactoe 3, gobblet 3, quarto 4)")
    cols: int = Field(description="number of columns (connect4 7, tictactoe, gobblet 3, quarto 4)")
    cells: Cells = Field(
        description="rows * cols stacks of piece codes, cell = row * cols + col, row 0 at the "
        "bottom; each stack bottom first, [] for an empty cell. " + PIECE_CODES
    )

    @model_validator(mode="after")
    def _size_matches(self) -> Board:
        if len(self.cells) != self.rows * self.cols:
            raise ValueError(
                f"a {self.rows}x{self.cols} board has {self.rows * self.cols} cells, "
                f"got {len(self.cells)}"
            )
        return self

    @classmethod
    def empty(cls, spec: GameSpec) -> Board:
        return cls(rows=spec.rows, cols=spec.cols, cells=((),) * spec.cells)

    @classmethod
    def from_pieces(cls, spec: GameSpec, pieces: Iterable[tuple[int, str]]) -> Board:
        """A board with one piece on each given cell (cells given twice stack in order)."""
        cells: list[tuple[str, ...]] = [()] * spec.cells
        for cell, piece in pieces:
            cells[cell] = (*cells[cell], piece)
        return cls(rows=spec.rows, cols=spec.cols, cells=tuple(cells))

    def top(self, cell: int) -> str | None:
        stack = self.cells[cell]
        return stack[-1] if stack else None

    def tops(self) -> dict[int, str]:
        return {i: s[-1] for i, s in enumerate(self.cells) if s}

    def place(self, cell: int, piece: str) -> Board:
        cells = list(self.cells)
        cells[cell] = (*cells[cell], piece)
        return self._with_cells(tuple(cells))

    def _with_cells(self, cells: Cells) -> Board:
        """This board with other cells, as many of them: valid by construction, so
        `built` without validation. The learner places pieces by the ten thousand;
        `model_copy` took twice as long."""
        fields = {"rows": self.rows, "cols": self.cols, "cells": cells}
        return built(Board, fields, {"rows", "cols", "cells"})

    def row_col(self, cell: int) -> tuple[int, int]:
        return divmod(cell, self.cols)

    def piece_count(self) -> Counter[str]:
        return Counter(p for stack in self.cells for p in stack)


def board_problems(spec: GameSpec, board: Board) -> list[str]:
    """Every reason the board is not physically possible in this game (empty: it is)."""
    return list(_each_problem(spec, board))


def is_possible(spec: GameSpec, board: Board) -> bool:
    """`not board_problems(spec, board)`, stopping at the first problem (none is worded):
    the learner asks this of every board it builds, and most Quarto variants fail."""
    return next(_each_problem(spec, board), None) is None


def _each_problem(spec: GameSpec, board: Board) -> Iterator[str]:
    if (board.rows, board.cols) != (spec.rows, spec.cols):
        yield f"{spec.title} is played on {spec.rows}x{spec.cols}, not {board.rows}x{board.cols}"
        return
    supply = dict(spec.supply)
    counts: dict[str, int] = {}
    for cell, stack in enumerate(board.cells):
        if not stack:
            continue
        for piece in stack:
            counts[piece] = counts.get(piece, 0) + 1
        unknown = [p for p in stack if p not in supply]
        if unknown:
            yield f"cell {cell} holds {unknown[0]!r}, which is no {spec.title} piece"
        if len(stack) > 1 and not spec.stacking:
            yield f"cell {cell} holds {len(stack)} pieces; {spec.title} does not stack"
        if spec.stacking and len(stack) > 1:
            sizes = [p[spec.feature_index("size")] for p in stack]
            if any(a >= b for a, b in itertools.pairwise(sizes)):
                yield f"cell {cell}: a piece may only cover a smaller one"
    for piece, count in counts.items():
        if piece in supply and count > supply[piece]:
            yield f"{count} x {spec.describe_piece(piece)}, but the game has {supply[piece]}"
    if spec.gravity:
        for cell, stack in enumerate(board.cells):
            below = cell - spec.cols
            if stack and below >= 0 and not board.cells[below]:
                row, col = board.row_col(cell)
                yield f"the {spec.piece_word} at row {row}, column {col} floats"


def require_valid(spec: GameSpec, board: Board) -> Board:
    problems = board_problems(spec, board)
    if problems:
        raise InvalidBoardError(f"not a legal {spec.title} board: " + "; ".join(problems))
    return board

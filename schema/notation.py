"""The one-line board notation people type: rows bottom-up joined by `/`.

Connect Four: six rows of seven characters, `.` empty, `Y` yellow, `R` red, e.g.
`YYYY.../......./......./......./......./.......`. Games whose pieces take one character
(Connect Four, tic-tac-toe) use the same form. Games with multi-character pieces
(Quarto, Gobblet) write each row as comma-separated cells, `.` for empty, a stack as
pieces joined by `+` bottom first: `TDRF,.,.,./...`.
"""

from __future__ import annotations

from showme.schema.board import Board, InvalidBoardError, require_valid
from showme.schema.game import GameSpec

EMPTY = "."


def _code_width(spec: GameSpec) -> int:
    return len(spec.features)


def format_board(spec: GameSpec, board: Board) -> str:
    rows = []
    for row in range(board.rows):
        stacks = board.cells[row * board.cols : (row + 1) * board.cols]
        if _code_width(spec) == 1 and not spec.stacking:
            rows.append("".join(s[-1] if s else EMPTY for s in stacks))
        else:
            rows.append(",".join("+".join(s) if s else EMPTY for s in stacks))
    return "/".join(rows)


def parse_board(spec: GameSpec, text: str) -> Board:
    """Read a board; wrong sizes, unknown pieces and impossible boards get a clear error."""
    rows = text.strip().split("/")
    if len(rows) != spec.rows:
        raise InvalidBoardError(
            f"{spec.title} needs {spec.rows} rows joined by '/', got {len(rows)}"
        )
    cells: list[tuple[str, ...]] = []
    for index, row in enumerate(rows):
        tokens = list(row) if _code_width(spec) == 1 and not spec.stacking else row.split(",")
        if len(tokens) != spec.cols:
            raise InvalidBoardError(
                f"row {index} has {len(tokens)} cells, {spec.title} rows have {spec.cols}"
            )
        for token in tokens:
            if token == EMPTY:
                cells.append(())
                continue
            pieces = tuple(token.split("+"))
            for piece in pieces:
                if spec.supply_of(piece) == 0:
                    allowed = ", ".join(code for code, _ in spec.supply)
                    raise InvalidBoardError(
                        f"unknown piece {piece!r} in row {index}: use {EMPTY!r} or one of {allowed}"
                    )
            cells.append(pieces)
    board = Board(rows=spec.rows, cols=spec.cols, cells=tuple(cells))
    return require_valid(spec, board)

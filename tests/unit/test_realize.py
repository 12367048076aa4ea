from showme.schema.board import Board, board_problems
from showme.schema.game import CONNECT4, QUARTO
from showme.service.knowledge.realize import realize, stack_onto
from showme.service.knowledge.rules import recognises_board


def _lines_of_three(board: Board, code: str) -> int:
    tops = board.tops()
    found = 0
    for cell, piece in tops.items():
        if piece != code:
            continue
        row, col = divmod(cell, 7)
        for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
            cells = [(row + i * dr, col + i * dc) for i in range(3)]
            if all(0 <= r < 6 and 0 <= c < 7 and tops.get(r * 7 + c) == code for r, c in cells):
                found += 1
    return found


def test_floating_pattern_gets_supports_that_make_no_line_of_three_fillers() -> None:
    high_row = [(35, "Y"), (36, "Y"), (37, "Y"), (38, "Y")]  # the top row
    board = realize(CONNECT4, high_row)
    assert board is not None
    assert board_problems(CONNECT4, board) == []
    fillers = {c: p for c, p in board.tops().items() if c not in dict(high_row)}
    holes = [r * 7 + c for r in range(5) for c in range(4)]
    assert all(c in fillers for c in holes)  # every hole under the row is filled
    yellow = sum(p == "Y" for p in board.tops().values())
    assert yellow - sum(p == "R" for p in board.tops().values()) == 1  # yellow moved last
    filler_board = Board.from_pieces(CONNECT4, sorted(fillers.items()))
    assert _lines_of_three(filler_board, "R") == 0
    assert _lines_of_three(filler_board, "Y") == 0


def test_reduced_vertical_is_filled_under_its_gap_without_completing_it() -> None:
    board = realize(CONNECT4, [(6, "Y"), (20, "Y"), (27, "Y")])
    assert board is not None and board.top(13) == "R"
    assert not recognises_board(
        board.tops(), frozenset({((6, "Y"), (13, "Y"), (20, "Y"), (27, "Y"))})
    )


def test_quarto_boards_never_repeat_a_piece_and_gravity_rules_placement() -> None:
    assert realize(QUARTO, [(0, "TDRF"), (1, "TDRF")]) is None
    empty = realize(CONNECT4, [(0, "Y")])
    assert empty is not None
    assert stack_onto(CONNECT4, empty, 8, "R") is None  # would float
    assert stack_onto(CONNECT4, empty, 7, "R") is not None

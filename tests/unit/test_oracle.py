from showme.clients.simulated.rules import game_lines, is_win, true_patterns
from showme.schema.board import Board
from showme.schema.game import CONNECT4, GOBBLET, QUARTO, TICTACTOE
from showme.schema.notation import parse_board


def test_line_counts() -> None:
    assert len(game_lines(CONNECT4)) == 69
    assert len(game_lines(TICTACTOE)) == 8
    assert len(game_lines(GOBBLET)) == 8
    assert len(game_lines(QUARTO)) == 10
    assert len(true_patterns(QUARTO, 1)) == 80  # 10 lines x 4 features x 2 values


def test_connect4_hand_checked_boards() -> None:
    assert is_win(
        CONNECT4, parse_board(CONNECT4, ".YYYY../......./......./......./......./......."), 1
    )
    assert not is_win(
        CONNECT4, parse_board(CONNECT4, ".YYYR../......./......./......./......./......."), 1
    )
    diagonal = "YRRR.../.YRR.../..YR.../...Y.../......./......."
    assert is_win(CONNECT4, parse_board(CONNECT4, diagonal), 1)
    assert not is_win(CONNECT4, parse_board(CONNECT4, diagonal), 2)
    vertical = "......R/......R/......R/......R/......./......."
    assert is_win(CONNECT4, parse_board(CONNECT4, vertical), 2)


def test_quarto_line_must_share_a_feature() -> None:
    sharing = Board.from_pieces(QUARTO, [(0, "TDRF"), (1, "TLQH"), (2, "TDQH"), (3, "TLRF")])
    assert is_win(QUARTO, sharing, 1)  # all tall
    nothing_shared = Board.from_pieces(QUARTO, [(0, "TDRF"), (1, "SLQH"), (2, "TLQF"), (3, "SDRH")])
    assert not is_win(QUARTO, nothing_shared, 1)
    three = Board.from_pieces(QUARTO, [(0, "TDRF"), (1, "TLQH"), (2, "TDQH")])
    assert not is_win(QUARTO, three, 1)


def test_gobblet_judges_the_visible_piece() -> None:
    line = Board.from_pieces(GOBBLET, [(0, "B1"), (1, "B2"), (2, "B3")])
    assert is_win(GOBBLET, line, 1)
    covered = Board.from_pieces(GOBBLET, [(0, "B1"), (0, "O3"), (1, "B2"), (2, "B3")])
    assert not is_win(GOBBLET, covered, 1)

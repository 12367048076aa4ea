import pytest

from showme.schema.board import Board, InvalidBoardError
from showme.schema.game import CONNECT4, GOBBLET, QUARTO
from showme.schema.notation import format_board, parse_board


def test_connect4_notation_round_trips() -> None:
    text = "YYYR.../..R..../......./......./......./......."
    board = parse_board(CONNECT4, text)
    assert board.top(0) == "Y"
    assert board.top(3) == "R"
    assert board.top(7 + 2) == "R"
    assert format_board(CONNECT4, board) == text


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("YYYY.../......./......./......./.......", "needs 6 rows"),
        ("YYYY..../......./......./......./......./.......", "row 0 has 8 cells"),
        ("YYYG.../......./......./......./......./.......", "unknown piece 'G'"),
        ("......./Y....../......./......./......./.......", "floats"),
    ],
)
def test_connect4_notation_rejects_malformed(text: str, message: str) -> None:
    with pytest.raises(InvalidBoardError, match=message):
        parse_board(CONNECT4, text)


def test_multi_character_pieces_and_stacks() -> None:
    board = Board.from_pieces(GOBBLET, [(0, "B1"), (0, "O3"), (4, "B2")])
    text = format_board(GOBBLET, board)
    assert text == "B1+O3,.,./.,B2,./.,.,."
    assert parse_board(GOBBLET, text) == board
    with pytest.raises(InvalidBoardError, match="smaller"):
        parse_board(GOBBLET, "O3+B1,.,./.,.,./.,.,.")
    with pytest.raises(InvalidBoardError, match="but the game has 1"):
        parse_board(QUARTO, "TDRF,TDRF,.,./.,.,.,./.,.,.,./.,.,.,.")

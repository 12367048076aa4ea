"""The web teacher refuses bad input in one line, before anything reaches dialogd or the
robot: answers that are no teacher act, impossible boards, wins with nothing marked, and
an address to serve on that is no HOST:PORT or is taken."""

import socket

import pytest

from showme.clients.cli import main
from showme.clients.web.answering import Refused, check_demonstration, parse_answer
from showme.schema.acts import Demonstration, Inform, Question, RequestNewWinCondition
from showme.schema.board import Board
from showme.schema.game import CONNECT4
from showme.schema.wire import AskQuestion


def _ask() -> AskQuestion:
    return AskQuestion(
        correlation_id="s.1",
        session_id="s",
        learner="ada",
        game="connect4",
        turn=1,
        question=Question(act=RequestNewWinCondition()),
        formal="RequestNewWinCondition()",
        nl="Could you show me a way to win?",
    )


def _demo(pieces: list[tuple[int, str]], pattern: tuple[int, ...]) -> Inform:
    board = Board.from_pieces(CONNECT4, pieces)
    return Inform(demonstration=Demonstration(board=board, pattern=pattern))


def test_an_answer_that_is_no_teacher_act_is_refused() -> None:
    with pytest.raises(Refused, match="not an answer"):
        parse_answer({"type": "Shrug"})
    assert parse_answer({"type": "Inform", "value": True}) == Inform(value=True)


@pytest.mark.parametrize(
    ("act", "reason"),
    [
        (_demo([(7, "Y"), (8, "Y"), (9, "Y"), (10, "Y")], (7, 8, 9, 10)), "floats"),
        (_demo([(0, "Y"), (1, "Y"), (2, "Y"), (3, "Y")], ()), "mark the pieces"),
        (_demo([(0, "Y"), (1, "Y"), (2, "Y")], (0, 1, 2, 3)), "only pieces on the board"),
    ],
)
def test_a_demonstration_that_cannot_be_is_refused_before_the_robot_moves(
    act: Inform, reason: str
) -> None:
    with pytest.raises(Refused, match=reason):
        check_demonstration(_ask(), act)


def test_a_good_demonstration_passes() -> None:
    check_demonstration(_ask(), _demo([(0, "Y"), (1, "Y"), (2, "Y"), (3, "Y")], (0, 1, 2, 3)))


def test_bad_http_address_is_one_line_and_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exit_info:
        main(["web", "--http", "localhost"])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err.strip()
    assert "--http wants HOST:PORT" in err and len(err.splitlines()) == 1


def test_an_address_in_use_is_one_line_and_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        assert main(["web", "--http", f"127.0.0.1:{port}"]) == 2
    err = capsys.readouterr().err.strip()
    assert f"cannot serve http on 127.0.0.1:{port}" in err and len(err.splitlines()) == 1

from dataclasses import replace

import pytest

from showme.clients.cli import main
from showme.clients.evaluation.sessions import run_session
from showme.clients.simulated.teacher import DemonstrationError, SimulatedTeacher
from showme.schema.acts import Demonstration, Inform, Question, RequestNewWinCondition
from showme.schema.board import Board
from showme.schema.events import SessionStarted
from showme.schema.game import CONNECT4
from showme.service.dialog.manager import AnswerError, decide_answer
from showme.service.knowledge.learner import replay


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (
            ["teach", "--game", "chess"],
            "unknown game 'chess': choose one of connect4, tictactoe, quarto, gobblet",
        ),
        (
            ["eval", "--policy", "greedy"],
            "unknown policy 'greedy': choose one of scripted, semi-random, visual, best, play, "
            "learned",
        ),
        (["eval", "--policy", "best,greedy"], "unknown policy 'greedy'"),
        (["eval", "--policy", "best,best"], "'best,best' names a policy twice"),
    ],
)
def test_unknown_choice_is_one_line_naming_the_choices(
    argv: list[str], needle: str, capsys
) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    assert exit_info.value.code == 2
    err = capsys.readouterr().err.strip()
    assert needle in err and len(err.splitlines()) == 1


def _state_after_start():  # type: ignore[no-untyped-def]
    started = SessionStarted(
        session_id="s", learner="l", game="connect4", policy="best", seed=0, params={}
    )
    return replay([started])


def test_bad_params_are_refused_in_one_line_before_anything_runs() -> None:
    with pytest.raises(ValueError, match="max_turns"):
        run_session("connect4", "best", 0, max_turns=0)


def test_floating_demonstration_is_refused_and_nothing_learned() -> None:
    state = _state_after_start()
    state = replace(state, turn=1)
    floating = Board.from_pieces(CONNECT4, [(8, "Y"), (9, "Y"), (10, "Y"), (11, "Y")])
    answer = Inform(demonstration=Demonstration(board=floating, pattern=(8, 9, 10, 11)))
    with pytest.raises(AnswerError, match="floats"):
        decide_answer(state, Question(act=RequestNewWinCondition()), answer)
    assert state.rules == ()


def test_demonstration_of_a_non_win_is_refused_by_the_teacher() -> None:
    teacher = SimulatedTeacher(CONNECT4, script=[(0, 1, 2)])
    with pytest.raises(DemonstrationError, match="not a win"):
        teacher.reply(Question(act=RequestNewWinCondition()))
    teacher = SimulatedTeacher(CONNECT4, script=[(8, 9, 10, 11)])
    # a teacher fills the supports, so this one is legal and a win
    act = teacher.reply(Question(act=RequestNewWinCondition()))
    assert isinstance(act, Inform) and act.demonstration is not None

"""A wrong "yes" that agrees with what the robot expected is caught by a picture: a
teacher who lies exactly once, on the generalisation that is false in the game, still
leaves `best` with full knowledge as the true rules judge it (before the pictures it
believed the lie: diagonals in connect4-straight, six in a row in Gomoku, any four pieces
in Quarto). And the pictures are positions of play with one claim: "this is a win"."""

from __future__ import annotations

from collections.abc import Callable

import pytest

from showme.clients.simulated.measure import knowledge_report
from showme.clients.simulated.rules import claim_holds
from showme.clients.simulated.sessions import run_session
from showme.clients.simulated.teacher import SimulatedTeacher
from showme.schema.acts import Question, RequestInfo
from showme.schema.board import board_problems
from showme.schema.game import game_spec


class LiesOnce(SimulatedTeacher):
    """The oracle, but wrong the first time it is asked a verbal question `about` picks."""

    def __init__(self, game: str, about: Callable[[RequestInfo], bool], seed: int) -> None:
        super().__init__(game_spec(game), seed=seed)
        self.about, self.lied, self.pictures = about, False, []  # type: ignore[var-annotated]

    def judge(self, question: Question) -> bool:
        truth = super().judge(question)
        act = question.act
        if isinstance(act, RequestInfo) and act.visual:
            self.pictures.append(question)
        if isinstance(act, RequestInfo) and not act.visual and not self.lied and self.about(act):
            self.lied = True
            return not truth
        return truth


def _functions(act: RequestInfo) -> str:
    return " ".join(f.formal() for f in act.functions)


CASES = {
    # the row turned to a diagonal wins, says the liar: the compound "moved and turned"
    "connect4-straight": lambda act: "Rotate(All)" in _functions(act),
    # a longer line wins too (Gomoku: exactly five)
    "gomoku": lambda act: "WinProperty(longer)" in _functions(act),
    # the one feature the pieces share does not matter: any four pieces would win
    "quarto": lambda act: (
        "WinProperty(" in _functions(act)
        and any(
            f.kind == "WinProperty" and f.feature in ("height", "color", "shape", "fill")
            for f in act.functions
        )
    ),
}


@pytest.mark.parametrize("game", sorted(CASES))
def test_one_wrong_yes_agreeing_with_the_prior_is_caught(game: str) -> None:
    caught = 0
    seeds = range(1, 4)
    for seed in seeds:
        teacher = LiesOnce(game, CASES[game], seed)
        result = run_session(game, "best", seed, teacher=teacher)
        assert teacher.lied
        report = knowledge_report(result.state)
        caught += report["precision"] == 1.0 and report["coverage"] == 1.0
        assert teacher.pictures, "no picture was shown"
    # Quarto's liar may hit a feature that does not matter (then the lie only narrows,
    # and the teacher's next demonstrations give the coverage back): all must end right
    assert caught == len(seeds)


@pytest.mark.parametrize("game", ["connect4", "gobblet", "quarto", "gomoku"])
def test_pictures_are_positions_of_play_that_the_truth_calls_wins(game: str) -> None:
    spec = game_spec(game)
    teacher = LiesOnce(game, lambda act: False, 1)
    run_session(game, "best", 1, teacher=teacher)
    assert teacher.pictures
    for question in teacher.pictures:
        assert len(question.boards) == 1 and question.claim == "all"
        assert board_problems(spec, question.boards[0]) == []
        assert claim_holds(spec, question.boards, "all", 1)  # what full knowledge implies

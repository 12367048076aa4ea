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
from showme.service.dialog.policies import TURN_COST, greedy
from showme.service.dialog.verification import Doubt, verification
from showme.service.sessions.policy_file import shipped_policies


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


@pytest.mark.slow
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


def _grouping(state, rng):  # type: ignore[no-untyped-def]
    """`best`, but the rule's and the game's pictures shown as one whenever both are due."""
    return greedy(state, TURN_COST, Doubt(group_below=1.0))


@pytest.fixture
def grouping(monkeypatch: pytest.MonkeyPatch) -> str:
    monkeypatch.setitem(shipped_policies(), "grouping", _grouping)
    return "grouping"


def _grouped(question: Question) -> bool:
    act = question.act
    kinds = {f.kind for f in act.functions} if isinstance(act, RequestInfo) else set()
    return bool(kinds & {"Translate", "Rotate"}) and bool(kinds & {"WinProperty", "AddPiece"})


@pytest.mark.parametrize("game", ["connect4", "connect5", "tictactoe-4x4"])
def test_one_grouped_picture_checks_the_rule_and_the_game_in_one_turn(
    game: str, grouping: str
) -> None:
    """With a reliable teacher the grouped picture replaces `best`'s two, the board is a
    win by the true rules, and the robot ends knowing exactly what `best` knows."""
    spec = game_spec(game)
    for seed in range(1, 3):
        teacher = LiesOnce(game, lambda act: False, seed)
        grouped = run_session(game, grouping, seed, teacher=teacher)
        alone = run_session(game, "best", seed)
        shown = [q for q in teacher.pictures if _grouped(q)]
        assert shown, "no grouped picture was shown"
        for question in shown:
            assert board_problems(spec, question.boards[0]) == []
            assert claim_holds(spec, question.boards, "all", 1)
        assert grouped.question_turns < alone.question_turns
        assert grouped.state.recognised() == alone.state.recognised()
        assert knowledge_report(grouped.state)["full_knowledge"]


def test_a_grouped_picture_catches_a_wrong_yes_and_the_rest_is_asked_again(grouping: str) -> None:
    """connect4-straight, the teacher lying once that a turned row wins: the grouped
    picture is denied (by the truth), every belief it checked that was heard once is
    asked again, and the robot ends with full knowledge."""
    game = "connect4-straight"
    for seed in range(1, 4):
        teacher = LiesOnce(game, CASES[game], seed)
        result = run_session(game, grouping, seed, teacher=teacher)
        assert teacher.lied and any(_grouped(q) for q in teacher.pictures)
        report = knowledge_report(result.state)
        assert report["precision"] == 1.0 and report["coverage"] == 1.0


def test_a_teacher_in_doubt_gets_the_pictures_one_by_one() -> None:
    """Just before the pictures of a Connect Four dialog (five beliefs heard once, each
    3-5 % likely wrong at `best`'s 10 % error, 10-16 % at 30 %): under the lower error the
    next picture is the grouped one; under the higher (a teacher who contradicted
    themselves) it is the rule's own, as `best` shows it."""
    state = run_session("connect4", "best", 1, max_turns=5).state
    trusted = verification(state, Doubt(error=0.1, group_below=0.3))
    doubted = verification(state, Doubt(error=0.3, group_below=0.3))
    plain = verification(state, Doubt())
    assert trusted is not None and doubted is not None and plain is not None
    kinds = lambda c: {f.kind for f in c.act.functions}  # noqa: E731
    assert {"Translate", "Rotate", "WinProperty", "AddPiece"} <= kinds(trusted)
    assert kinds(doubted) == kinds(plain) == {"Translate", "Rotate"}


def test_the_teachers_mistakes_are_the_same_for_the_same_question_asked_the_same_time() -> None:
    """Common random numbers: a policy that skips a question meets the same mistakes on
    the questions it does ask as one that asked it (the mistakes do not share a stream
    with each other or with the demonstrations)."""
    game = "connect4"

    class Records(SimulatedTeacher):
        def judge(self, question: Question) -> bool:
            questions.append(question)
            return super().judge(question)

    questions: list[Question] = []
    run_session(game, "best", 5, teacher=Records(game_spec(game), seed=5))
    assert len(questions) >= 4

    def answers(asked: list[Question]) -> dict[str, list[bool]]:
        teacher = SimulatedTeacher(game_spec(game), seed=7, noise=0.5)
        heard: dict[str, list[bool]] = {}
        for question in asked:
            heard.setdefault(question.act.formal(), []).append(teacher.judge(question))
        return heard

    every = answers(questions + questions)  # each asked twice
    fewer = answers(questions[1:] + questions[1:])
    assert all(fewer[k] == every[k] for k in fewer)
    assert any(len(set(v)) > 1 for v in every.values())  # mistakes do happen at 0.5

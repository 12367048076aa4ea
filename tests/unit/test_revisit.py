"""What the robot does when the teacher's answers disagree with each other: a picture of
several beliefs that is answered wrongly (every time) turns none of them, so the words
heard on each decide; and a demonstration recognised but for its features (a square
sharing the shape where the first square's rule wants the colour) revisits the wrong
"no other shared feature wins" instead of founding rule after rule (quarto-squares with
noise 0.1 ran 113 and 150 exchanges so). Judged by the true rules."""

from __future__ import annotations

import pytest

from showme.clients.evaluation.measure import knowledge_report
from showme.clients.evaluation.sessions import run_session
from showme.clients.simulated.rules import coverage_counts
from showme.clients.simulated.teacher import SimulatedTeacher
from showme.schema.acts import Question, RequestInfo
from showme.schema.events import BeliefValue
from showme.schema.functions import WinProperty
from showme.schema.game import game_spec
from showme.service.knowledge.geometry import Pattern
from showme.service.knowledge.rules import Rule, recognised_patterns


class WrongOnPictures(SimulatedTeacher):
    """The oracle, but wrong on every picture that checks more than one thing."""

    def judge(self, question: Question) -> bool:
        truth = super().judge(question)
        act = question.act
        several = isinstance(act, RequestInfo) and act.visual and len(act.functions) > 1
        return not truth if several else truth


class SaysNoOtherFeature(SimulatedTeacher):
    """The oracle, but "no" the first time it is asked whether another shared feature
    wins too (in words)."""

    lied = False

    def judge(self, question: Question) -> bool:
        truth = super().judge(question)
        act = question.act
        asks = isinstance(act, RequestInfo) and not act.visual
        if asks and not self.lied and WinProperty(feature="shared") in act.functions:
            self.lied = True
            return False
        return truth


@pytest.mark.slow
def test_pictures_answered_wrongly_every_time_turn_no_belief() -> None:
    for game in ("connect4", "quarto"):
        for seed in (1, 2):
            teacher = WrongOnPictures(game_spec(game), seed=seed)
            report = knowledge_report(run_session(game, "best", seed, teacher=teacher).state)
            assert (report["coverage"], report["precision"]) == (1.0, 1.0), (game, seed)


@pytest.mark.slow
def test_a_square_shown_again_in_another_feature_revisits_the_first_rule() -> None:
    game = "quarto-squares"
    for seed in (1, 2, 3):
        honest = run_session(game, "best", seed).question_turns
        teacher = SaysNoOtherFeature(game_spec(game), seed=seed)
        result = run_session(game, "best", seed, teacher=teacher)
        assert teacher.lied
        report = knowledge_report(result.state)
        assert (report["coverage"], report["precision"]) == (1.0, 1.0), seed
        assert result.question_turns <= 2 * honest, (seed, result.question_turns, honest)


def test_a_rule_carrying_features_its_pieces_do_not_share_claims_only_its_pieces() -> None:
    """The first square says the height counts; a diagonal whose pieces share only the
    colour, carrying those features, must not claim any four pieces there (it did)."""
    spec = game_spec("quarto-squares")
    yes, no = BeliefValue(p=1.0, confidence=1.0, yes=1), BeliefValue(confidence=1.0, no=1)
    square = frozenset({(2, "TLQH"), (3, "TDRF"), (6, "TLRH"), (7, "TDQH")})
    first = Rule(id=1, player=1, base=Pattern(pivot=2, pieces=square))
    for name, value in (("height", yes), ("color", no), ("shape", no), ("fill", no)):
        first = first.with_belief("property", name, value)
    diagonal = frozenset({(0, "SLQF"), (5, "TLRF"), (10, "TLQH"), (15, "SLQH")})
    later = Rule(id=2, player=1, base=Pattern(pivot=0, pieces=diagonal))
    later = later.with_belief("property", "as_before", yes)
    claimed = recognised_patterns(spec, (first, later))
    _, true_claims = coverage_counts(spec, 1, claimed)
    assert true_claims == len(claimed)
    assert tuple(sorted(diagonal)) in claimed  # what was shown is still a win

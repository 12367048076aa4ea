"""Two wrong answers on one rule's moves must not cost the right one: the shapes of
connect4-straight seeds 103 and 119 at `--noise 0.1` (docs/learning.md, "At noise 0.1").

A teacher says "no" to "in any row?" and then "yes" to "turned too?" (both wrong). The
robot hears "in any row?" a third time to settle the first two. That question used to
show its rows turned as well, since the rule held the unchecked "turned wins": truly
answered "no", the row lost its moves (precision 0.957 and a rule that cannot move).
And a picture of "moved and turned" that disagrees cannot say which one is wrong:
counted against both, it wore the right "moved" down while the wrong "turned" was kept.
"""

from __future__ import annotations

from showme.clients.evaluation.measure import knowledge_report
from showme.clients.evaluation.sessions import run_session
from showme.clients.simulated.teacher import SimulatedTeacher
from showme.schema.acts import Question, RequestInfo
from showme.schema.events import BeliefValue
from showme.schema.functions import Rotate, Translate
from showme.schema.game import game_spec
from showme.service.dialog.verification import verification
from showme.service.knowledge.denotation import denote
from showme.service.knowledge.extension import Moves, closure
from showme.service.knowledge.geometry import pattern_from
from showme.service.knowledge.learner import LearnerState
from showme.service.knowledge.rules import Rule
from showme.service.knowledge.snapshot import state_from_json, state_to_json

GAME = "connect4-straight"
ROW = [(1, "Y"), (2, "Y"), (3, "Y"), (4, "Y")]
YES = BeliefValue(p=1.0, confidence=1.0, yes=1)
NO = BeliefValue(p=0.0, confidence=1.0, no=1)
TIED = BeliefValue(p=1.0, confidence=1.0, yes=1, no=1)


def _state(beliefs: dict[tuple[str, str], BeliefValue]) -> LearnerState:
    """A learner of one rule, the row, that heard `beliefs` in the order given."""
    rule = Rule(id=1, player=1, base=pattern_from(ROW), beliefs=beliefs)
    return LearnerState(game=GAME, rules=(rule,))


def _boards(beliefs: dict[tuple[str, str], BeliefValue], *functions: Translate | Rotate) -> int:
    boards, _ = denote(_state(beliefs), RequestInfo(rule=1, functions=functions))
    return len(boards)


def test_asked_again_a_move_assumes_only_what_was_heard_before_it() -> None:
    # "in any row" (no, yes: tied), then "turned too" (yes): asked again, "in any row"
    # shows its 24 rows, not the 69 lines the unchecked turn would add
    tied_then_turned = {("translate", "All"): TIED, ("rotate", "All"): YES}
    assert _boards(tied_then_turned, Translate()) == 24
    # a move heard before is still taken for granted: "turned" asked after "moved"
    # shows what a yes would make the rule recognise, every line moved and turned
    assert _boards({("translate", "All"): YES}, Rotate()) == 69
    # and one heard before the asked move was first heard is too
    turned_then_tied = {("rotate", "All"): YES, ("translate", "All"): TIED}
    assert _boards(turned_then_tied, Translate()) == 69
    # a denied move adds nothing
    assert _boards({("rotate", "All"): NO, ("translate", "All"): TIED}, Translate()) == 24


class WrongOnMovesOnce(SimulatedTeacher):
    """The oracle, but wrong on the first rule's first "in any row?" (says no) and its
    first "turned too?" asked alone (says yes)."""

    def __init__(self, seed: int) -> None:
        super().__init__(game_spec(GAME), seed=seed)
        self.lies: set[str] = set()

    def judge(self, question: Question) -> bool:
        truth = super().judge(question)
        act = question.act
        if not isinstance(act, RequestInfo) or act.visual or act.rule != 1:
            return truth
        asked = " ".join(f.formal() for f in act.functions)
        if asked in ("Translate(All)", "Rotate(All)") and asked not in self.lies:
            self.lies.add(asked)
            return not truth
        return truth


def test_a_wrong_no_on_moving_and_a_wrong_yes_on_turning_cost_the_row_nothing() -> None:
    spec = game_spec(GAME)
    for seed in range(1, 4):
        teacher = WrongOnMovesOnce(seed)
        result = run_session(GAME, "best", seed, teacher=teacher)
        assert teacher.lies == {"Translate(All)", "Rotate(All)"}
        report = knowledge_report(result.state)
        assert (report["coverage"], report["precision"]) == (1.0, 1.0), seed
        # the first line keeps exactly its moves (the truth: a straight line moves, and
        # precision 1 says every place it recognises is a true win); before, the third
        # "in any row?" showed turned lines too, was answered "no", and the teacher had
        # to show the line again elsewhere: 27 exchanges instead of 21
        first = result.state.rules[0]
        moved = closure(first.base, Moves(translate_all=True), spec.rows, spec.cols)
        assert first.members(spec) == moved, seed
        assert result.question_turns <= 18 + 4, seed  # noiseless 18, each lie asked again


def test_after_a_no_on_moving_a_picture_checks_one_move_alone() -> None:
    # "in any row": no, yes, yes; "turned too": yes. A picture of both that disagreed
    # would not say which is wrong: the one more likely wrong (turned, a lower prior
    # and one answer) is pictured alone, at the base (a diagonal through the row's end)
    moved = BeliefValue(p=1.0, confidence=1.0, yes=2, no=1)
    check = verification(_state({("translate", "All"): moved, ("rotate", "All"): YES}))
    assert check is not None and isinstance(check.act, RequestInfo) and check.act.visual
    kinds = [f.kind for f in check.act.functions]
    assert kinds == ["Rotate"], kinds
    # with no "no" heard, one picture checks both (moved and turned), as before
    check = verification(_state({("translate", "All"): YES, ("rotate", "All"): YES}))
    assert check is not None and isinstance(check.act, RequestInfo)
    assert sorted(f.kind for f in check.act.functions) == ["Rotate", "Translate"]


def test_a_snapshot_keeps_the_order_beliefs_were_heard_in() -> None:
    heard = {("translate", "All"): TIED, ("rotate", "All"): YES}
    back = state_from_json(state_to_json(_state(heard)))
    assert list(back.rules[0].beliefs) == [("translate", "All"), ("rotate", "All")]
    assert back.rules[0].assumed_moves([("translate", "All")]) == Moves()

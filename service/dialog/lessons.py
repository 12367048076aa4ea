"""The `play` policy: the learning turn a game leaves behind (docs/design.md section 7).

A game ends with a lesson when the robot claimed a win that the teacher denied, or when
the opponent won with a pattern the robot did not see (`GameEnded.lesson`). The next
session of this policy asks one question about it, then finishes:

* an unseen loss: "Could you show me another way to win?", so that the teacher, who saw
  the game, can show the line that beat the robot;
* a denied claim: the question whose answer made the robot see that win. A pattern short
  of the full count came from believing that quantity does not matter: the quantity
  question again. A moved copy of a rule's pattern: "is this a win?" about that very
  board.

Asking again about a settled belief is what a denial at the board is evidence for; the
answer then moves the belief by the same update as any other answer.
"""

from __future__ import annotations

from showme.schema.acts import RequestInfo, RequestNewWinCondition, RobotAct
from showme.schema.functions import Translate, WinProperty
from showme.service.dialog.actions import Candidate, effects_of
from showme.service.knowledge.draws import SeededDraws
from showme.service.knowledge.learner import LearnerState
from showme.service.knowledge.rules import Rule


def _candidate(state: LearnerState, act: RobotAct, category: str) -> Candidate:
    return Candidate(act, category, effects_of(state, act))


def _translation(state: LearnerState, rule: Rule, cells: tuple[int, ...]) -> tuple[int, int] | None:
    cols = state.spec.cols
    base = rule.base.cells
    if len(base) != len(cells):
        return None
    (r0, c0), (r1, c1) = divmod(base[0], cols), divmod(cells[0], cols)
    offset = (r1 - r0, c1 - c0)
    moved = tuple(
        sorted((r + offset[0]) * cols + c + offset[1] for r, c in (divmod(x, cols) for x in base))
    )
    return offset if moved == tuple(sorted(cells)) and offset != (0, 0) else None


def claim_question(state: LearnerState, cells: tuple[int, ...], board: str) -> Candidate | None:
    """The question that may undo the belief behind a denied claim on these cells."""
    if not state.rules:
        return None
    full = max(len(r.base.pieces) for r in state.rules)
    if len(cells) < full:
        rule = state.game_belief_rule("property", "quantity") or state.rules[0]
        act = RequestInfo(
            player=rule.player, rule=rule.id, functions=(WinProperty(feature="quantity"),)
        )
        return _candidate(state, act, "property")
    for rule in state.rules:
        offset = _translation(state, rule, cells)
        if offset is not None:
            act = RequestInfo(
                player=rule.player,
                rule=rule.id,
                functions=(Translate(offset=offset),),
                win_value=True,
                visual=True,
            )
            return _candidate(state, act, "visual")
    return None


def from_play(state: LearnerState, rng: SeededDraws) -> Candidate | None:
    lesson = state.lesson
    if lesson is None or state.turn > 1:
        return None
    if lesson.kind == "unseen_loss":
        known = tuple(sorted(state.recognised()))
        return Candidate(RequestNewWinCondition(known=known), "new_rule")
    return claim_question(state, lesson.cells, lesson.board)

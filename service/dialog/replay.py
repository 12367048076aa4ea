"""Replay a recorded log through the current code and say where it first differs.

Two checks, one pass. The fold: every recorded belief update must start from the belief the
fold holds at that moment. The dialog: at every recorded exchange the current policy must
ask the recorded question (same act, same boards), and the recorded teacher answer must
cause the recorded events. A change in behaviour shows as the first divergence: the
session, the turn, what the log expected and what the code gave.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from showme.schema.acts import Question, RobotAct, TeacherAct
from showme.schema.events import (
    BeliefUpdated,
    BeliefValue,
    DemonstrationObserved,
    Event,
    RuleInitialized,
    TurnExchanged,
)
from showme.schema.notation import format_board, parse_board
from showme.service.dialog.manager import decide_answer, decide_next_question
from showme.service.knowledge.learner import LearnerState, evolve

_CONSEQUENCES = (DemonstrationObserved, RuleInitialized, BeliefUpdated)
_VOLATILE = {"timings", "images"}


@dataclass(frozen=True)
class Divergence:
    session_id: str
    turn: int
    expected: str
    got: str

    def __str__(self) -> str:
        return (
            f"session {self.session_id}, turn {self.turn}: expected {self.expected}, got {self.got}"
        )


def _dump(event: Event) -> dict[str, Any]:
    return event.model_dump(mode="json", exclude=_VOLATILE)


def _check_question(state: LearnerState, exchange: TurnExchanged) -> Divergence | None:
    asked = decide_next_question(state)
    recorded: RobotAct = exchange.agent.act  # type: ignore[assignment]
    if asked.act != recorded:
        return Divergence(exchange.session_id, exchange.turn, recorded.formal(), asked.act.formal())
    shown = tuple(format_board(state.spec, b) for b in asked.boards)
    if shown != exchange.boards or asked.claim != exchange.claim:
        return Divergence(
            exchange.session_id,
            exchange.turn,
            f"{len(exchange.boards)} boards, claim {exchange.claim}",
            f"{len(asked.boards)} boards, claim {asked.claim}",
        )
    return None


def _check_consequences(
    state: LearnerState, exchange: TurnExchanged, recorded: list[Event]
) -> Divergence | None:
    answer: TeacherAct = exchange.teacher.act  # type: ignore[assignment]
    boards = tuple(parse_board(state.spec, text) for text in exchange.boards)
    question = Question(act=exchange.agent.act, boards=boards, claim=exchange.claim)
    derived = decide_answer(state, question, answer, exchange.timings, exchange.images)
    got = [_dump(e) for e in derived]
    expected = [_dump(e) for e in [exchange, *recorded]]
    for want, have in zip(expected, got, strict=False):
        if want != have:
            return Divergence(exchange.session_id, exchange.turn, _brief(want), _brief(have))
    if len(expected) != len(got):
        return Divergence(
            exchange.session_id, exchange.turn, f"{len(expected)} events", f"{len(got)} events"
        )
    return None


def _brief(payload: dict[str, Any]) -> str:
    if payload["type"] == "BeliefUpdated":
        return f"{payload['component']}[{payload['position']}] -> {payload['after']['p']:.3f}"
    return str(payload["type"])


def _check_belief(state: LearnerState, event: BeliefUpdated) -> Divergence | None:
    held = state.rule(event.rule).belief(event.component, event.position) or BeliefValue()
    if held != event.before:
        where = f"{event.component}[{event.position}] of rule {event.rule} before the update"
        return Divergence(
            event.session_id, event.turn, f"{where} = {event.before.p:.3f}", f"{held.p:.3f}"
        )
    return None


def check_log(events: Sequence[Event]) -> Divergence | None:
    """None when the current code reproduces the log exactly; else the first difference."""
    state = LearnerState()
    index = 0
    while index < len(events):
        event = events[index]
        if not isinstance(event, TurnExchanged):
            state = evolve(state, event)
            index += 1
            continue
        end = index + 1
        while end < len(events) and isinstance(events[end], _CONSEQUENCES):
            end += 1
        consequences = list(events[index + 1 : end])
        divergence = _check_question(state, event) or _check_consequences(
            state, event, consequences
        )
        if divergence:
            return divergence
        for recorded in (event, *consequences):
            if isinstance(recorded, BeliefUpdated) and (problem := _check_belief(state, recorded)):
                return problem
            state = evolve(state, recorded)
        index = end
    return None

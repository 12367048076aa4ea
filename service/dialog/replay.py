"""Replay a recorded log through the current code and say where it first differs.

Two checks, one pass. The fold: every recorded belief update must start from the belief the
fold holds at that moment. The dialog: at every recorded exchange the current policy must
ask the recorded question (same act, same boards), and the recorded teacher answer must
cause the recorded events. A change in behaviour shows as the first divergence: the
session, the turn, what the log expected and what the code gave.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from showme.schema.acts import Question, RobotAct, TeacherAct
from showme.schema.events import (
    BeliefUpdated,
    BeliefValue,
    DemonstrationObserved,
    Event,
    MovePlayed,
    RuleInitialized,
    SessionFinished,
    TurnExchanged,
)
from showme.schema.notation import format_board, parse_board
from showme.service.dialog.manager import decide_answer, decide_next_question
from showme.service.dialog.policies import Policy
from showme.service.knowledge.learner import LearnerState, evolve
from showme.service.play.decide import robot_move
from showme.service.play.position import MoveRules

_CONSEQUENCES = (DemonstrationObserved, RuleInitialized, BeliefUpdated, SessionFinished)
#: What a replay does not compare: measurements, image digests, and the words of each side
#: (a sentence may be reworded without changing what is asked or what an answer teaches;
#: the act, its boards and claim, and the belief updates are compared).
_VOLATILE: dict[str, Any] = {"timings": True, "images": True, "agent": {"nl"}, "teacher": {"nl"}}


@dataclass(frozen=True)
class FieldDifference:
    path: str
    expected: Any
    got: Any

    def __str__(self) -> str:
        return f"{self.path}: expected {self.expected!r}, got {self.got!r}"


@dataclass(frozen=True)
class Divergence:
    """Where a log and the current code part: the turn, the event, every differing field."""

    session_id: str
    turn: int
    expected: str
    got: str
    event: str = ""
    fields: tuple[FieldDifference, ...] = ()

    def __str__(self) -> str:
        head = f"session {self.session_id}, turn {self.turn}"
        if self.fields:
            lines = "".join(f"\n  {difference}" for difference in self.fields)
            return f"{head}, {self.event}: {len(self.fields)} field(s) differ:{lines}"
        return f"{head}: expected {self.expected}, got {self.got}"


def _dump(event: Event) -> dict[str, Any]:
    return event.model_dump(mode="json", exclude=_VOLATILE)


def field_differences(expected: Any, got: Any, path: str = "") -> list[FieldDifference]:
    """Every leaf where two JSON values differ, by dotted path (list items by index)."""
    if isinstance(expected, dict) and isinstance(got, dict):
        found: list[FieldDifference] = []
        for key in sorted(set(expected) | set(got), key=str):
            where = f"{path}.{key}" if path else str(key)
            found += field_differences(expected.get(key), got.get(key), where)
        return found
    if isinstance(expected, list) and isinstance(got, list) and len(expected) == len(got):
        found = []
        for index, (want, have) in enumerate(zip(expected, got, strict=True)):
            found += field_differences(want, have, f"{path}[{index}]")
        return found
    return [] if expected == got else [FieldDifference(path or "(value)", expected, got)]


def _check_question(
    state: LearnerState, exchange: TurnExchanged, policies: Mapping[str, Policy]
) -> Divergence | None:
    asked = decide_next_question(state, policies)
    recorded: RobotAct = exchange.agent.act  # type: ignore[assignment]
    if asked.act != recorded:
        return Divergence(
            exchange.session_id,
            exchange.turn,
            recorded.formal(),
            asked.act.formal(),
            "the question asked",
            tuple(
                field_differences(
                    recorded.model_dump(mode="json"), asked.act.model_dump(mode="json"), "act"
                )
            ),
        )
    shown = tuple(format_board(state.spec, b) for b in asked.boards)
    if shown != exchange.boards or asked.claim != exchange.claim:
        return Divergence(
            exchange.session_id,
            exchange.turn,
            f"{len(exchange.boards)} boards, claim {exchange.claim}",
            f"{len(asked.boards)} boards, claim {asked.claim}",
            "the boards of the question",
            tuple(
                field_differences(
                    {"boards": list(exchange.boards), "claim": exchange.claim},
                    {"boards": list(shown), "claim": asked.claim},
                )
            ),
        )
    return None


def _check_consequences(
    state: LearnerState, exchange: TurnExchanged, recorded: list[Event]
) -> Divergence | None:
    """Re-derive the exchange from its recorded inputs (question, answer, observed board)."""
    answer: TeacherAct = exchange.teacher.act  # type: ignore[assignment]
    spec = state.spec
    boards = tuple(parse_board(spec, text) for text in exchange.boards)
    question = Question(act=exchange.agent.act, boards=boards, claim=exchange.claim)
    observed = parse_board(spec, exchange.observed_board) if exchange.observed_board else None
    derived = decide_answer(
        state,
        question,
        answer,
        observed=observed,
        timings=exchange.timings,
        images=exchange.images,
    )
    got = [_dump(e) for e in derived]
    expected = [_dump(e) for e in [exchange, *recorded]]
    for want, have in zip(expected, got, strict=False):
        if want != have:
            where = f"event {want['type']}"
            differences = field_differences(want, have)
            return Divergence(
                exchange.session_id,
                exchange.turn,
                _brief(want),
                _brief(have),
                where,
                tuple(differences),
            )
    if len(expected) != len(got):
        return Divergence(
            exchange.session_id,
            exchange.turn,
            f"{len(expected)} events ({', '.join(e['type'] for e in expected)})",
            f"{len(got)} events ({', '.join(e['type'] for e in got)})",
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
            event.session_id,
            event.turn,
            f"{where} = {event.before.p:.3f}",
            f"{held.p:.3f}",
            f"event BeliefUpdated ({where})",
            tuple(
                field_differences(
                    event.before.model_dump(mode="json"), held.model_dump(mode="json"), "before"
                )
            ),
        )
    return None


def _check_move(state: LearnerState, event: MovePlayed) -> Divergence | None:
    """A robot's move must be the one its search makes from the state (docs/design.md section 7)."""
    if event.by != "robot":
        return None
    cell, piece, give = robot_move(state, event.depth)
    rules = MoveRules(state.spec)
    chosen = event.cell if event.aimed is None else event.aimed
    expected = {"cell": chosen, "piece": event.piece, "give": event.give}
    got = {
        "cell": cell,
        "piece": None if piece < 0 else rules.pieces[piece],
        "give": None if give < 0 else rules.pieces[give],
    }
    if expected == got:
        return None
    return Divergence(
        event.session_id,
        event.ply,
        f"the robot's move at cell {event.cell}",
        f"cell {cell}",
        "event MovePlayed",
        tuple(field_differences(expected, got, "move")),
    )


def check_log(events: Sequence[Event], policies: Mapping[str, Policy]) -> Divergence | None:
    """None when the current code reproduces the log exactly; else the first difference.
    `policies`: the table the log's sessions name their policies in (the edge's)."""
    state = LearnerState()
    index = 0
    while index < len(events):
        event = events[index]
        if not isinstance(event, TurnExchanged):
            if isinstance(event, MovePlayed) and (problem := _check_move(state, event)):
                return problem
            state = evolve(state, event)
            index += 1
            continue
        end = index + 1
        while end < len(events) and isinstance(events[end], _CONSEQUENCES):
            end += 1
        consequences = list(events[index + 1 : end])
        divergence = _check_question(state, event, policies) or _check_consequences(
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

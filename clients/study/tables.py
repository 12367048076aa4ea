"""A learner's event log as tidy tables: one row per exchange, per belief change, per session.

Columns are documented in docs/study.md. Every value is a plain scalar (str, int, float,
bool or None), so CSV, Parquet and pandas read the rows without a custom parser. The
knowledge columns are `clients.evaluation.measure` on the learner as it stood at the
session's last event: the true rules of the game, never the robot's own beliefs.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from datetime import datetime
from typing import Any

from showme.clients.evaluation.measure import knowledge_report
from showme.schema.acts import Affirm, Inform, Negate, answer_value
from showme.schema.events import (
    BeliefUpdated,
    SessionFinished,
    SessionPaused,
    SessionStarted,
    TurnExchanged,
)
from showme.schema.game import UnknownGameError
from showme.schema.game_file import GameFileError
from showme.service.knowledge.learner import LearnerState, evolve
from showme.service.store.port import RecordedEvent

Row = dict[str, Any]
STUDY_PARAMS = ("study", "participant", "condition")

EXCHANGE_COLUMNS: dict[str, type] = {
    "learner": str, "session": str, "study": str, "participant": str, "condition": str,
    "game": str, "policy": str, "turn": int, "question_kind": str, "question_formal": str,
    "question": str, "claim": str, "boards": int, "answer_kind": str, "answer_formal": str,
    "answer": str, "affirmed": bool, "demonstrated": str, "answer_ms": float,
    "recorded_at": str, "beliefs_updated": int, "belief_changes": str,
}  # fmt: skip
BELIEF_COLUMNS: dict[str, type] = {
    "learner": str, "session": str, "participant": str, "condition": str, "turn": int,
    "rule": int, "component": str, "position": str, "p_before": float, "p_after": float,
    "confidence_before": float, "confidence_after": float, "yes_after": int, "no_after": int,
}  # fmt: skip
SESSION_COLUMNS: dict[str, type] = {
    "learner": str, "session": str, "study": str, "participant": str, "condition": str,
    "game": str, "policy": str, "teacher": str, "seed": int, "p_u": float, "max_turns": int,
    "owner": str, "resumed_from": str, "status": str, "reason": str, "exchanges": int,
    "turns": int, "started_at": str, "ended_at": str, "duration_s": float, "rules": int,
    "recognised_patterns": int, "true_patterns": int, "coverage": float, "precision": float,
    "full_knowledge": bool,
}  # fmt: skip
TABLES: dict[str, dict[str, type]] = {
    "exchanges": EXCHANGE_COLUMNS,
    "beliefs": BELIEF_COLUMNS,
    "sessions": SESSION_COLUMNS,
}
"""Each table's columns and the type of their values (None where a value is missing)."""


@dataclass
class Tables:
    exchanges: list[Row] = field(default_factory=list)
    beliefs: list[Row] = field(default_factory=list)
    sessions: list[Row] = field(default_factory=list)

    def rows(self, table: str) -> list[Row]:
        return {"exchanges": self.exchanges, "beliefs": self.beliefs, "sessions": self.sessions}[
            table
        ]

    def extend(self, other: Tables) -> None:
        self.exchanges += other.exchanges
        self.beliefs += other.beliefs
        self.sessions += other.sessions


def stream_tables(records: Sequence[RecordedEvent]) -> Tables:
    """The tables of one learner's stream, in the order its events were committed."""
    by_session: dict[str, list[RecordedEvent]] = {}
    for record in records:
        by_session.setdefault(record.event.session_id, []).append(record)
    last = {r.event.session_id: i for i, r in enumerate(records)}
    tables = Tables()
    started: dict[str, tuple[SessionStarted, datetime]] = {}
    open_rows: dict[tuple[str, int], Row] = {}
    state = LearnerState()
    for index, record in enumerate(records):
        event = record.event
        state = evolve(state, event)
        if isinstance(event, SessionStarted):
            started[event.session_id] = (event, record.recorded_at)
        opening = started.get(event.session_id)
        if opening is None:
            continue  # a played game's events: they are not teaching sessions
        if isinstance(event, TurnExchanged):
            row = _exchange(opening[0], event, record.recorded_at)
            tables.exchanges.append(row)
            open_rows[(event.session_id, event.turn)] = row
        elif isinstance(event, BeliefUpdated):
            tables.beliefs.append(_belief(opening[0], event))
            _note_change(open_rows.get((event.session_id, event.turn)), event)
        if last[event.session_id] == index:
            tables.sessions.append(_session(opening, by_session[event.session_id], state))
    return tables


def _tags(start: SessionStarted) -> Row:
    return {name: start.params.get(name) for name in STUDY_PARAMS}


def _exchange(start: SessionStarted, event: TurnExchanged, at: datetime) -> Row:
    teacher = event.teacher.act
    demonstration = getattr(teacher, "demonstration", None)
    answer_ms = event.timings.get("answer_ms")
    return {
        "learner": start.learner,
        "session": event.session_id,
        **_tags(start),
        "game": start.game,
        "policy": start.policy,
        "turn": event.turn,
        "question_kind": event.agent.act.type,
        "question_formal": event.agent.formal,
        "question": event.agent.nl,
        "claim": event.claim,
        "boards": len(event.boards),
        "answer_kind": teacher.type.removeprefix("Teacher"),
        "answer_formal": event.teacher.formal,
        "answer": event.teacher.nl,
        "affirmed": answer_value(teacher)
        if isinstance(teacher, Affirm | Negate | Inform)
        else None,
        "demonstrated": (
            " ".join(str(c) for c in demonstration.pattern) if demonstration else None
        ),
        "answer_ms": None if answer_ms is None else float(answer_ms),
        "recorded_at": at.isoformat(),
        "beliefs_updated": 0,
        "belief_changes": "",
    }


def _belief(start: SessionStarted, event: BeliefUpdated) -> Row:
    return {
        "learner": start.learner,
        "session": event.session_id,
        "participant": start.params.get("participant"),
        "condition": start.params.get("condition"),
        "turn": event.turn,
        "rule": event.rule,
        "component": event.component,
        "position": event.position,
        "p_before": event.before.p,
        "p_after": event.after.p,
        "confidence_before": event.before.confidence,
        "confidence_after": event.after.confidence,
        "yes_after": event.after.yes,
        "no_after": event.after.no,
    }


def _note_change(row: Row | None, event: BeliefUpdated) -> None:
    """The exchange's own summary of what it changed: `rule:component:position before>after`."""
    if row is None:
        return
    change = (
        f"{event.rule}:{event.component}:{event.position} {event.before.p:.3g}>{event.after.p:.3g}"
    )
    row["beliefs_updated"] += 1
    row["belief_changes"] = (
        f"{row['belief_changes']}; {change}" if row["belief_changes"] else change
    )


def _session(
    opening: tuple[SessionStarted, datetime], records: list[RecordedEvent], state: LearnerState
) -> Row:
    start, started_at = opening
    exchanges = [r.event for r in records if isinstance(r.event, TurnExchanged)]
    ended_at = records[-1].recorded_at
    final = records[-1].event
    status = (
        "finished"
        if isinstance(final, SessionFinished)
        else "paused"
        if isinstance(final, SessionPaused)
        else "running"
    )
    return {
        "learner": start.learner,
        "session": start.session_id,
        **_tags(start),
        "game": start.game,
        "policy": start.policy,
        "teacher": start.teacher,
        "seed": start.seed,
        "p_u": float(start.params.get("p_u", 1.0)),
        "max_turns": start.params.get("max_turns"),
        "owner": start.owner,
        "resumed_from": start.resumed_from,
        "status": status,
        "reason": getattr(final, "reason", None),
        "exchanges": len(exchanges),
        "turns": sum(1 for e in exchanges if e.agent.act.type not in ("Start", "Finish")),
        "started_at": started_at.isoformat(),
        "ended_at": ended_at.isoformat(),
        "duration_s": (ended_at - started_at).total_seconds(),
        "rules": len(state.rules),
        **_knowledge(state),
    }


def _knowledge(state: LearnerState) -> Row:
    """Coverage, precision and full knowledge by the true rules; None where the game is
    not known here (a game file that is not on this machine)."""
    try:
        report = knowledge_report(state)
    except (UnknownGameError, GameFileError):
        report = {}
    return {
        "recognised_patterns": report.get("recognised_patterns"),
        "true_patterns": report.get("true_patterns"),
        "coverage": report.get("coverage"),
        "precision": report.get("precision"),
        "full_knowledge": report.get("full_knowledge"),
    }

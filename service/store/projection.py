"""The sessions projection: one summary row per session, derived from its events.

Pure: `project` folds one event into a row. The store applies it inside the very
transaction that appends the event, so the listing can never disagree with the log.
"""

from __future__ import annotations

from dataclasses import replace
from datetime import datetime

from showme.schema.events import (
    Event,
    SessionFinished,
    SessionPaused,
    SessionResumed,
    SessionStarted,
    TurnExchanged,
)
from showme.service.store.port import SessionSummary


def project(
    row: SessionSummary | None, stream_id: str, version: int, at: datetime, event: Event
) -> SessionSummary:
    """The session's row after `event` (stored at `version` of `stream_id`, at `at`)."""
    if row is None:
        row = _opened(stream_id, version, at, event)
    row = replace(row, updated_at=at, last_version=version)
    if isinstance(event, SessionStarted):
        return replace(
            row,
            learner=event.learner,
            game=event.game,
            policy=event.policy,
            teacher=event.teacher,
            status="active",
        )
    if isinstance(event, TurnExchanged):
        return replace(row, turns=row.turns + 1)
    if isinstance(event, SessionPaused):
        return replace(row, status="paused", reason=event.reason)
    if isinstance(event, SessionResumed):
        return replace(row, status="active", reason=event.reason)
    if isinstance(event, SessionFinished):
        return replace(row, status="finished", finished_at=at, reason=event.reason)
    return row


def _opened(stream_id: str, version: int, at: datetime, event: Event) -> SessionSummary:
    """A new row; a session seen without its SessionStarted (an imported slice) still shows."""
    return SessionSummary(
        session_id=event.session_id,
        stream_id=stream_id,
        learner=stream_id,
        game="",
        policy="",
        teacher="",
        status="active",
        turns=0,
        started_at=at,
        updated_at=at,
        finished_at=None,
        reason=None,
        last_version=version,
    )

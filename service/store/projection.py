"""The sessions projection: one summary row per session, derived from its events.

Pure: `project` folds one event into a row. The store applies it inside the very
transaction that appends the event, so the listing can never disagree with the log.
Most events (a turn exchange and its belief updates) only count a turn and move the row's
clock and version: `advances` says so, and the store then runs one small UPDATE of those
three columns instead of reading, folding and rewriting the whole row.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from datetime import datetime
from typing import Any

from showme.schema.events import (
    Event,
    GameEnded,
    GameStarted,
    MovePlayed,
    SessionFinished,
    SessionPaused,
    SessionResumed,
    SessionStarted,
    TurnExchanged,
)
from showme.service.store.port import SessionSummary

LIFECYCLE = (SessionStarted, SessionPaused, SessionResumed, SessionFinished, GameStarted, GameEnded)
"""The events that change more of a row than its turn count, clock and version."""
TURNS = (TurnExchanged, MovePlayed)
"""The events a row counts as turns: a game's moves are its turns."""
Placed = tuple[int, datetime, Event]
"""An event with the stream version and the time it is stored at."""


@dataclass(frozen=True, slots=True)
class Advance:
    """What plain events do to their session's existing row: `turns` more turns, and the
    row stamped with the last one's time and version."""

    session_id: str
    turns: int
    at: datetime
    last_version: int


def advances(placed: Sequence[Placed]) -> list[Advance] | None:
    """The projection of `placed` as advances, one per session in order of appearance;
    None when one of them is a lifecycle event and needs `project`. Equal to folding the
    events with `project` wherever the session's row exists already."""
    found: dict[str, list[Any]] = {}
    for version, at, event in placed:
        if isinstance(event, LIFECYCLE):
            return None
        row = found.get(event.session_id)
        if row is None:
            found[event.session_id] = [isinstance(event, TURNS), at, version]
        else:
            row[0] += isinstance(event, TURNS)
            row[1], row[2] = at, version
    return [Advance(s, int(turns), at, v) for s, (turns, at, v) in found.items()]


def project(
    row: SessionSummary | None, stream_id: str, version: int, at: datetime, event: Event
) -> SessionSummary:
    """The session's row after `event` (stored at `version` of `stream_id`, at `at`)."""
    if row is None:
        row = _opened(stream_id, version, at, event)
    changes: dict[str, object] = {"updated_at": at, "last_version": version}
    if isinstance(event, SessionStarted):
        changes.update(
            learner=event.learner,
            game=event.game,
            policy=event.policy,
            teacher=event.teacher,
            status="active",
        )
    elif isinstance(event, TurnExchanged):
        changes["turns"] = row.turns + 1
    elif isinstance(event, SessionPaused):
        changes.update(status="paused", reason=event.reason)
    elif isinstance(event, SessionResumed):
        changes.update(status="active", reason=event.reason)
    elif isinstance(event, SessionFinished):
        changes.update(status="finished", finished_at=at, reason=event.reason)
    # A game is listed like a session: policy `play`, the opponent as its teacher, its
    # moves as its turns, and its result as the reason it ended.
    elif isinstance(event, GameStarted):
        changes.update(game=event.game, policy="play", teacher=event.opponent)
    elif isinstance(event, MovePlayed):
        changes["turns"] = row.turns + 1
    elif isinstance(event, GameEnded):
        changes.update(status="finished", finished_at=at, reason=f"{event.result}: {event.reason}")
    return replace(row, **changes)  # type: ignore[arg-type]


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

"""The event store in this process's memory: for the runs that keep nothing.

`showme eval`, the in-process demo and the benches run the one session engine like dialogd
does, through the store port; when nothing is to be kept they use this adapter instead of
a database. It keeps the port's contract (optimistic concurrency, the sessions projection,
snapshots) so the engine cannot tell, and it encodes a payload only when one is exported.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from datetime import datetime

from showme.schema.events import Event
from showme.service.store.errors import ConcurrencyError
from showme.service.store.port import (
    EventStore,
    JsonObject,
    RecordedEvent,
    SessionSummary,
    Snapshot,
    SnapshotPolicy,
    StateSource,
    StoredRecord,
)
from showme.service.store.projection import advances, project
from showme.service.store.rows import decode_record, record_of, utc_now


class InMemoryEventStore(EventStore):
    def __init__(self, policy: SnapshotPolicy | None = None) -> None:
        self.policy = policy or SnapshotPolicy()
        self._events: list[RecordedEvent] = []
        self._streams: dict[str, list[RecordedEvent]] = {}
        self._sessions: dict[str, SessionSummary] = {}
        self._snapshots: dict[str, Snapshot] = {}
        self._leases: dict[str, str] = {}

    def append(
        self,
        stream_id: str,
        expected_version: int,
        events: Sequence[Event],
        *,
        state: StateSource | None = None,
    ) -> list[int]:
        if not events:
            return []
        stream = self._streams.setdefault(stream_id, [])
        if len(stream) != expected_version:
            raise ConcurrencyError(stream_id, expected_version, len(stream))
        now = utc_now()
        new_version = expected_version + len(events)
        placed = [(expected_version + i, now, e) for i, e in enumerate(events, 1)]
        plan = advances(placed)
        if plan is not None and all(a.session_id in self._sessions for a in plan):
            # Plain events only advance their rows (turns, clock, version), as in SQL.
            positions = [self._record(stream_id, stream, now, e) for e in events]
            for a in plan:
                row = self._sessions[a.session_id]
                self._sessions[a.session_id] = replace(
                    row, turns=row.turns + a.turns, updated_at=a.at, last_version=a.last_version
                )
        else:
            positions = [self._add(stream_id, stream, now, e) for e in events]
        if state is not None and self.policy.due(expected_version, new_version):
            self.save_snapshot(
                stream_id, new_version, state.dump(), state_version=state.state_version
            )
        return positions

    def _add(self, stream_id: str, stream: list[RecordedEvent], at: datetime, e: Event) -> int:
        position = self._record(stream_id, stream, at, e)
        row = self._sessions.get(e.session_id)
        self._sessions[e.session_id] = project(row, stream_id, len(stream), at, e)
        return position

    def _record(self, stream_id: str, stream: list[RecordedEvent], at: datetime, e: Event) -> int:
        recorded = RecordedEvent(len(self._events) + 1, stream_id, len(stream) + 1, at, e)
        self._events.append(recorded)
        stream.append(recorded)
        return recorded.position

    def import_records(self, records: Sequence[StoredRecord]) -> list[int]:
        positions = []
        for record in records:
            stream = self._streams.setdefault(record.stream_id, [])
            if record.stream_version != len(stream) + 1:
                raise ConcurrencyError(record.stream_id, record.stream_version - 1, len(stream))
            event = decode_record(record)
            positions.append(self._add(record.stream_id, stream, record.recorded_at, event))
        return positions

    def read(
        self, stream_id: str, *, after: int = 0, limit: int | None = None
    ) -> list[RecordedEvent]:
        tail = self._streams.get(stream_id, [])[after:]
        return tail[:limit] if limit is not None else tail

    def read_all(self, *, after: int = 0, limit: int | None = None) -> list[RecordedEvent]:
        tail = self._events[after:]
        return tail[:limit] if limit is not None else tail

    def read_records(
        self, *, stream_id: str | None = None, session_id: str | None = None
    ) -> list[StoredRecord]:
        return [
            record_of(r.stream_id, r.stream_version, r.recorded_at, r.event)
            for r in self._events
            if (stream_id is None or r.stream_id == stream_id)
            and (session_id is None or r.event.session_id == session_id)
        ]

    def stream_version(self, stream_id: str) -> int:
        return len(self._streams.get(stream_id, []))

    def latest_snapshot(self, stream_id: str) -> Snapshot | None:
        return self._snapshots.get(stream_id)

    def save_snapshot(
        self, stream_id: str, version: int, state: JsonObject, *, state_version: int
    ) -> None:
        self._snapshots[stream_id] = Snapshot(stream_id, version, state_version, state, utc_now())

    def sessions(self, *, learner: str | None = None) -> list[SessionSummary]:
        rows = sorted(self._sessions.values(), key=lambda r: (r.started_at, r.session_id))
        return [r for r in rows if learner is None or r.learner == learner]

    def session(self, session_id: str) -> SessionSummary | None:
        return self._sessions.get(session_id)

    def session_events(self, session_id: str) -> list[RecordedEvent]:
        return [r for r in self._events if r.event.session_id == session_id]

    def claim_lease(self, name: str, holder: str, ttl_s: float) -> str | None:
        """A memory store has one process: whoever asks first holds the name."""
        current = self._leases.setdefault(name, holder)
        return None if current == holder else current

    def release_lease(self, name: str, holder: str) -> None:
        if self._leases.get(name) == holder:
            del self._leases[name]

    def lease_holder(self, name: str) -> str | None:
        return self._leases.get(name)

    def close(self) -> None:
        self._events, self._streams, self._sessions, self._snapshots = [], {}, {}, {}

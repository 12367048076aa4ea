"""The event store in this process's memory: for the runs that keep nothing.

`showme eval`, the in-process demo and the benches run the one session engine like dialogd
does, through the store port; when nothing is to be kept they use this adapter instead of
a database. It keeps the port's contract (optimistic concurrency, the sessions projection,
snapshots, rows exported as they were imported, an import that lands whole or not at all)
so the engine cannot tell; `tests/integration/store` holds it to the same contract as the
SQL stores. It encodes a payload only when one is exported.
"""

from __future__ import annotations

import json
import threading
from collections.abc import Sequence
from dataclasses import replace
from datetime import datetime
from itertools import groupby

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
from showme.service.store.rows import decode_record, record_of, utc, utc_now


class InMemoryEventStore(EventStore):
    """One lock makes each call atomic, as a transaction does in SQL: two threads on one
    learner conflict instead of repeating a version."""

    def __init__(self, policy: SnapshotPolicy | None = None) -> None:
        self.policy = policy or SnapshotPolicy()
        self._lock = threading.RLock()
        self._events: list[RecordedEvent] = []
        self._streams: dict[str, list[RecordedEvent]] = {}
        self._sessions: dict[str, SessionSummary] = {}
        self._snapshots: dict[str, Snapshot] = {}
        self._imported: dict[int, StoredRecord] = {}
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
        with self._lock:
            return self._append(stream_id, expected_version, events, state)

    def _append(
        self,
        stream_id: str,
        expected_version: int,
        events: Sequence[Event],
        state: StateSource | None,
    ) -> list[int]:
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
        """Every record is decoded and every stream checked before anything is written,
        so a refused import leaves the store as it was (SQL rolls its transaction back)."""
        decoded = [(r, decode_record(r)) for r in records]
        with self._lock:
            versions = {s: len(events) for s, events in self._streams.items()}
            for stream_id, group in groupby(records, key=lambda r: r.stream_id):
                items = list(group)
                first = items[0].stream_version - 1
                if [r.stream_version for r in items] != list(
                    range(first + 1, first + 1 + len(items))
                ):
                    raise ValueError(f"stream {stream_id!r}: versions not contiguous")
                if versions.get(stream_id, 0) != first:
                    raise ConcurrencyError(stream_id, first, versions.get(stream_id, 0))
                versions[stream_id] = first + len(items)
            positions = []
            for record, event in decoded:
                stream = self._streams.setdefault(record.stream_id, [])
                position = self._add(record.stream_id, stream, utc(record.recorded_at), event)
                self._imported[position] = record
                positions.append(position)
            return positions

    def read(
        self, stream_id: str, *, after: int = 0, limit: int | None = None
    ) -> list[RecordedEvent]:
        with self._lock:
            tail = self._streams.get(stream_id, [])[after:]
        return tail[:limit] if limit is not None else tail

    def read_all(self, *, after: int = 0, limit: int | None = None) -> list[RecordedEvent]:
        with self._lock:
            tail = self._events[after:]
        return tail[:limit] if limit is not None else tail

    def read_records(
        self, *, stream_id: str | None = None, session_id: str | None = None
    ) -> list[StoredRecord]:
        """An imported row comes back as it was written (an old schema version stays old,
        as in SQL); an appended event is encoded now."""
        with self._lock:
            chosen = [
                r
                for r in self._events
                if (stream_id is None or r.stream_id == stream_id)
                and (session_id is None or r.event.session_id == session_id)
            ]
            imported = dict(self._imported)
        return [self._stored(r, imported.get(r.position)) for r in chosen]

    @staticmethod
    def _stored(r: RecordedEvent, imported: StoredRecord | None) -> StoredRecord:
        record = imported or record_of(r.stream_id, r.stream_version, r.recorded_at, r.event)
        return replace(record, recorded_at=r.recorded_at, position=r.position)

    def stream_version(self, stream_id: str) -> int:
        with self._lock:
            return len(self._streams.get(stream_id, []))

    def latest_snapshot(self, stream_id: str) -> Snapshot | None:
        with self._lock:
            return self._snapshots.get(stream_id)

    def save_snapshot(
        self, stream_id: str, version: int, state: JsonObject, *, state_version: int
    ) -> None:
        """The state is kept as its JSON reads back, as a database would keep it: a caller
        that changes its dict later, or a tuple in it, cannot make the snapshot differ."""
        stored = json.loads(json.dumps(state))
        snapshot = Snapshot(stream_id, version, state_version, stored, utc_now())
        with self._lock:
            current = self._snapshots.get(stream_id)
            if current is None or current.version <= version:
                self._snapshots[stream_id] = snapshot

    def sessions(self, *, learner: str | None = None) -> list[SessionSummary]:
        with self._lock:
            rows = sorted(self._sessions.values(), key=lambda r: (r.started_at, r.session_id))
        return [r for r in rows if learner is None or r.learner == learner]

    def session(self, session_id: str) -> SessionSummary | None:
        with self._lock:
            return self._sessions.get(session_id)

    def session_events(self, session_id: str) -> list[RecordedEvent]:
        with self._lock:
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
        with self._lock:
            self._events, self._streams, self._sessions = [], {}, {}
            self._snapshots, self._imported = {}, {}

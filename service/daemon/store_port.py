"""The event store as dialogd sees it: a port, and two small implementations.

The port is the part of the store branch's `EventStore` that dialogd needs, with the same
method names and argument order (`append(stream_id, expected_version, events)`,
`read(stream_id, after=)`, `stream_version`, `sessions(learner=)`), declared as a Protocol
so `SqlAlchemyEventStore` satisfies it as it is. Until that store is merged,
`InMemoryEventStore` serves tests and the demo, and `JsonlEventStore` (one JSON line per
event, fsynced per append) lets a restarted dialogd find everything it committed.
"""

from __future__ import annotations

import json
import os
import threading
from collections.abc import Sequence
from dataclasses import dataclass, replace
from datetime import UTC, datetime
from pathlib import Path
from typing import Protocol

from pydantic import TypeAdapter

from showme.schema.events import Event, SessionStarted

#: Session status after each kind of event, in the store branch's words.
_STATUS = {"SessionPaused": "paused", "SessionResumed": "active", "SessionFinished": "finished"}
EVENT: TypeAdapter[Event] = TypeAdapter(Event)


class ConcurrencyError(RuntimeError):
    """Someone else appended to the stream since the caller last read it."""


class Recorded(Protocol):
    @property
    def stream_id(self) -> str: ...
    @property
    def stream_version(self) -> int: ...
    @property
    def event(self) -> Event: ...


class Summary(Protocol):
    @property
    def session_id(self) -> str: ...
    @property
    def stream_id(self) -> str: ...
    @property
    def status(self) -> str: ...


class EventStore(Protocol):
    def append(self, stream_id: str, expected_version: int, events: Sequence[Event]) -> object:
        """Append as versions expected_version+1..; all or nothing."""

    def read(self, stream_id: str, *, after: int = 0) -> Sequence[Recorded]: ...

    def stream_version(self, stream_id: str) -> int: ...

    def sessions(self, *, learner: str | None = None) -> Sequence[Summary]: ...


@dataclass(frozen=True)
class RecordedEvent:
    position: int
    stream_id: str
    stream_version: int
    recorded_at: datetime
    event: Event


@dataclass(frozen=True)
class SessionSummary:
    session_id: str
    stream_id: str
    learner: str
    status: str


class InMemoryEventStore:
    """Streams in a dict: exact, fast, and gone when the process ends."""

    def __init__(self) -> None:
        self._streams: dict[str, list[RecordedEvent]] = {}
        self._position = 0
        self._lock = threading.Lock()

    def append(self, stream_id: str, expected_version: int, events: Sequence[Event]) -> list[int]:
        with self._lock:
            stream = self._streams.setdefault(stream_id, [])
            if len(stream) != expected_version:
                raise ConcurrencyError(
                    f"{stream_id}: expected version {expected_version}, it is {len(stream)}"
                )
            base = len(stream)
            records = [self._record(stream_id, base + i + 1, e) for i, e in enumerate(events)]
            self._persist(records)
            stream.extend(records)
            return [r.position for r in records]

    def _record(self, stream_id: str, version: int, event: Event) -> RecordedEvent:
        self._position += 1
        return RecordedEvent(self._position, stream_id, version, datetime.now(UTC), event)

    def _persist(self, records: list[RecordedEvent]) -> None:
        """Durable implementations write here, before the records become visible."""

    def read(self, stream_id: str, *, after: int = 0) -> list[RecordedEvent]:
        with self._lock:
            return list(self._streams.get(stream_id, [])[after:])

    def stream_version(self, stream_id: str) -> int:
        with self._lock:
            return len(self._streams.get(stream_id, []))

    def sessions(self, *, learner: str | None = None) -> list[SessionSummary]:
        """Every session, from folding each stream: small stores only (the SQL store
        keeps a projection instead)."""
        rows: list[SessionSummary] = []
        with self._lock:
            streams = {k: [r.event for r in v] for k, v in self._streams.items()}
        for stream_id, events in streams.items():
            if learner is not None and stream_id != learner:
                continue
            for event in events:
                if isinstance(event, SessionStarted):
                    rows.append(SessionSummary(event.session_id, stream_id, stream_id, "active"))
                elif rows and event.session_id == rows[-1].session_id:
                    status = _STATUS.get(event.type)
                    if status is not None:
                        rows[-1] = replace(rows[-1], status=status)
        return rows


class JsonlEventStore(InMemoryEventStore):
    """The in-memory store, made durable by one fsynced JSON line per event."""

    def __init__(self, path: str | Path) -> None:
        super().__init__()
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        if self.path.exists():
            for line in self.path.read_text().splitlines():
                if line.strip():
                    self._load(json.loads(line))

    def _load(self, row: dict[str, object]) -> None:
        stream_id = str(row["stream_id"])
        stream = self._streams.setdefault(stream_id, [])
        self._position = int(str(row["position"]))
        event = EVENT.validate_python(row["event"])
        at = datetime.fromisoformat(str(row["recorded_at"]))
        stream.append(RecordedEvent(self._position, stream_id, len(stream) + 1, at, event))

    def _persist(self, records: list[RecordedEvent]) -> None:
        lines = "".join(
            json.dumps(
                {
                    "position": r.position,
                    "stream_id": r.stream_id,
                    "stream_version": r.stream_version,
                    "recorded_at": r.recorded_at.isoformat(),
                    "event": r.event.model_dump(mode="json"),
                }
            )
            + "\n"
            for r in records
        )
        with self.path.open("a") as out:
            out.write(lines)
            out.flush()
            os.fsync(out.fileno())


def open_event_store(url: str) -> EventStore:
    """`memory:` | `jsonl:PATH` | any SQLAlchemy URL (through the store package, once merged)."""
    if url in ("memory:", "memory://", ""):
        return InMemoryEventStore()
    if url.startswith("jsonl:"):
        return JsonlEventStore(url.removeprefix("jsonl:").removeprefix("//"))
    from showme.service.store import open_store

    store: EventStore = open_store(url)
    return store

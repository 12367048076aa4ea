"""The event store as a port: what the dialog service needs, whatever the database.

One stream per learner (a robot's knowledge of one game); its events are numbered
1, 2, 3, ... by `stream_version`, and every event also gets a global `position` across all
streams. `append` takes the version the caller last saw and fails with `ConcurrencyError`
if someone else wrote since: that is the whole concurrency story. One `append` is one
transaction: a turn exchange and its belief updates land together or not at all.

The port is four small ones, so that code asks for what it uses: `Recorder` (the
streams and their snapshots), `SessionsView` (the sessions projection), `Archive` (rows
as stored, for export and import) and `Leases`. `EventStore` is all four on one database,
which an adapter implements and whoever opens a store holds; `tests/integration/store`
runs one contract over every adapter.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from datetime import datetime
from typing import Any

from showme.schema.events import Event

JsonObject = dict[str, Any]


@dataclass(frozen=True, slots=True)
class StateSource:
    """The learner state after an append, for a snapshot: `dump` gives it as JSON in the
    format `state_version`, and is called only when a snapshot is due. The writer names
    the format it writes, as `resume`'s caller names the one it reads: a store-wide
    default would stamp a new format with an old number, and every reader would then
    ignore every snapshot and fold the whole stream."""

    state_version: int
    dump: Callable[[], JsonObject]


@dataclass(frozen=True)
class StoredRecord:
    """An event as stored: its envelope and its payload exactly as written, never upcast."""

    stream_id: str
    stream_version: int
    session_id: str
    type: str
    schema_version: int
    recorded_at: datetime
    payload: JsonObject
    position: int | None = None


@dataclass(frozen=True)
class RecordedEvent:
    """A domain event read back, upcast to the current schema, with where it sits."""

    position: int
    stream_id: str
    stream_version: int
    recorded_at: datetime
    event: Event


@dataclass(frozen=True)
class Snapshot:
    """A learner state as of `version`; `state_version` is the format of `state`."""

    stream_id: str
    version: int
    state_version: int
    state: JsonObject
    taken_at: datetime


@dataclass(frozen=True)
class SnapshotPolicy:
    """Snapshot when an append crosses a multiple of `every` stream versions.

    A snapshot is only a cache of the fold: its `state_version` (given by the writer,
    `StateSource`) names the format of the state, and a reader that expects another
    format ignores the snapshot and folds.
    """

    every: int = 250
    keep: int = 2

    def due(self, old_version: int, new_version: int) -> bool:
        return self.every > 0 and new_version // self.every > old_version // self.every


@dataclass(frozen=True)
class SessionSummary:
    """One row of the sessions projection, for listing without folding anything."""

    session_id: str
    stream_id: str
    learner: str
    game: str
    policy: str
    teacher: str
    status: str
    turns: int
    started_at: datetime
    updated_at: datetime
    finished_at: datetime | None
    reason: str | None
    last_version: int


class Recorder(ABC):
    """The learners' streams: append with the version last seen, read, and snapshots.

    Everything a learner's life needs (the engine's commits, `resume`); the other ports
    are views and tools beside it.
    """

    @abstractmethod
    def append(
        self,
        stream_id: str,
        expected_version: int,
        events: Sequence[Event],
        *,
        state: StateSource | None = None,
    ) -> list[int]:
        """Append `events` as versions expected_version+1..; return their positions."""

    @abstractmethod
    def read(
        self, stream_id: str, *, after: int = 0, limit: int | None = None
    ) -> list[RecordedEvent]:
        """The stream's events with version > `after`, oldest first."""

    @abstractmethod
    def read_all(self, *, after: int = 0, limit: int | None = None) -> list[RecordedEvent]:
        """Every stream's events with global position > `after`, in position order."""

    @abstractmethod
    def stream_version(self, stream_id: str) -> int:
        """The last version written to the stream (0: it does not exist)."""

    @abstractmethod
    def latest_snapshot(self, stream_id: str) -> Snapshot | None:
        """The newest snapshot of the stream, whatever its state format."""

    @abstractmethod
    def save_snapshot(
        self, stream_id: str, version: int, state: JsonObject, *, state_version: int
    ) -> None:
        """Store a snapshot (in format `state_version`) taken outside an append."""


class SessionsView(ABC):
    """The sessions projection, kept by every append: sessions listed without a fold."""

    @abstractmethod
    def sessions(self, *, learner: str | None = None) -> list[SessionSummary]:
        """The sessions projection, oldest first, optionally for one learner."""

    @abstractmethod
    def session(self, session_id: str) -> SessionSummary | None:
        """One session of the projection."""

    @abstractmethod
    def session_events(self, session_id: str) -> list[RecordedEvent]:
        """The events of one session, in stream order."""


class Archive(ABC):
    """Rows as stored, out and in: what `export` writes and `import` reads back."""

    @abstractmethod
    def read_records(
        self, *, stream_id: str | None = None, session_id: str | None = None
    ) -> list[StoredRecord]:
        """Stored rows as written (for export), filtered by stream and/or session."""

    @abstractmethod
    def import_records(self, records: Sequence[StoredRecord]) -> list[int]:
        """Write foreign rows as they are, in one transaction; each stream must continue."""


class Leases(ABC):
    """Names held by one live process at a time (see `store.leases`)."""

    @abstractmethod
    def claim_lease(self, name: str, holder: str, ttl_s: float) -> str | None:
        """Take or renew the lease `name` for `holder` for `ttl_s` seconds: None when it is
        now held by `holder`, else the live holder that has it (see `store.leases`)."""

    @abstractmethod
    def release_lease(self, name: str, holder: str) -> None:
        """Give the lease up (nothing happens when `holder` does not hold it)."""

    @abstractmethod
    def lease_holder(self, name: str) -> str | None:
        """Who holds the lease now (None: nobody alive)."""


class EventStore(Recorder, SessionsView, Archive, Leases):
    """What an adapter provides: every port on one database, and `close`. Implementations:
    `SqlAlchemyEventStore` (SQLite, PostgreSQL) and `InMemoryEventStore`. Code that needs
    one port asks for that port; whoever opens a store holds this and closes it."""

    @abstractmethod
    def close(self) -> None:
        """Release connections; the store is unusable afterwards."""

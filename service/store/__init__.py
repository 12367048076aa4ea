"""The event store: the only place where learners meet a database.

`open_store(url)` gives a migrated `EventStore`; `resolve_db_url` finds the URL the way
the command line does; `resume` folds a learner back from its snapshot and events.
"""

from __future__ import annotations

from showme.service.store import mapper
from showme.service.store.engine import Synchronous, create_store_engine, resolve_db_url
from showme.service.store.errors import (
    ConcurrencyError,
    DatabaseLockedError,
    EventDecodeError,
    ImportFileError,
    InvalidEventError,
    LeaseHeldError,
    MissingUpcasterError,
    NewerSchemaVersionError,
    StoreError,
    UnknownEventTypeError,
)
from showme.service.store.port import (
    Archive,
    EventStore,
    Leases,
    RecordedEvent,
    Recorder,
    SessionSummary,
    SessionsView,
    Snapshot,
    SnapshotPolicy,
    StateSource,
    StoredRecord,
)
from showme.service.store.resume import Resumed, resume
from showme.service.store.rows import utc_now
from showme.service.store.sql import Clock, SqlAlchemyEventStore


def open_store(
    url: str,
    *,
    synchronous: Synchronous = "FULL",
    busy_timeout_s: float = 5.0,
    policy: SnapshotPolicy | None = None,
    clock: Clock = utc_now,
) -> SqlAlchemyEventStore:
    """A store on `url`, its schema brought to the head revision first."""
    from showme.migrations import upgrade_to_head

    engine = create_store_engine(url, synchronous=synchronous, busy_timeout_s=busy_timeout_s)
    store = SqlAlchemyEventStore(engine, policy=policy, clock=clock, busy_timeout_s=busy_timeout_s)
    store.migrate(upgrade_to_head)
    return store


def upgrade_database(url: str) -> str:
    """`showme db upgrade`: migrate the database at `url` to head; return the revision."""
    store = open_store(url)
    store.close()
    from showme.migrations import head_revision

    return head_revision()


__all__ = [
    "Archive",
    "ConcurrencyError",
    "DatabaseLockedError",
    "EventDecodeError",
    "EventStore",
    "ImportFileError",
    "InvalidEventError",
    "LeaseHeldError",
    "Leases",
    "MissingUpcasterError",
    "NewerSchemaVersionError",
    "RecordedEvent",
    "Recorder",
    "Resumed",
    "SessionSummary",
    "SessionsView",
    "Snapshot",
    "SnapshotPolicy",
    "SqlAlchemyEventStore",
    "StateSource",
    "StoreError",
    "StoredRecord",
    "Synchronous",
    "UnknownEventTypeError",
    "mapper",
    "open_store",
    "resolve_db_url",
    "resume",
]

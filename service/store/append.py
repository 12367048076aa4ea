"""The append hot path: the three statements a turn exchange runs, built once per store.

A plain exchange reads its stream's version (under the write lock), inserts its events in
one batch, and advances its session's row (turns, clock, version) in one UPDATE.
Everything rarer (a lifecycle event's full projection, imports) stays in `sql.py` on
SQLAlchemy Core, in a transaction SQLAlchemy manages on the same writer connection, and
may use these statements inside it too.

`CoreStatements` is the path for PostgreSQL (and any other database): SQLAlchemy Core
statements built once, events inserted as one batch (`insertmanyvalues` with RETURNING).

`SqliteStatements` is for speed, and makes **raw `sqlite3` driver calls** on the DBAPI
connection under the store's writer, which SQLAlchemy opened and configured (PRAGMAs).
Per exchange, SQLAlchemy's statement building, result handling and transaction events
cost about three times what SQLite itself takes, and on SQLite its multi-row insert with
ordered RETURNING falls back to one statement per row. So a plain exchange (no lifecycle
event; its snapshot, when one is due, included) runs as one raw transaction, `BEGIN
IMMEDIATE` to `COMMIT`, in `append_plain`; when it finds no session row to advance it
rolls back and the store takes the general path. The `sqlite3` module keeps every
statement prepared (its cache is keyed by the SQL text). The events go in by one
`executemany`, and their positions follow from `last_insert_rowid()`: AUTOINCREMENT hands
a writer holding the write lock consecutive positions, and reading them back with
RETURNING cost more than the inserts. Datetimes are bound with the very bind processor
of the column's SQLAlchemy type, a payload is the JSON pydantic writes in one pass
(`mapper.encode_json`): the same rows as the Core path writes, the payload text compact.
"""

from __future__ import annotations

import sqlite3
from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from datetime import datetime
from typing import Any

from sqlalchemy import (
    ColumnElement,
    Connection,
    Dialect,
    bindparam,
    delete,
    func,
    insert,
    select,
    update,
)
from sqlalchemy.exc import IntegrityError

from showme.schema.events import Event
from showme.service.store import mapper
from showme.service.store import tables as t
from showme.service.store.errors import ConcurrencyError
from showme.service.store.port import JsonObject
from showme.service.store.projection import Advance

_EVENT_COLUMNS = (
    "stream_id",
    "stream_version",
    "session_id",
    "type",
    "schema_version",
    "recorded_at",
    "payload",
)


class AppendStatements(ABC):
    """The statements of an append, run inside the writer's transaction."""

    @abstractmethod
    def stream_version(self, conn: Connection, stream_id: str) -> int:
        """The stream's last version (0: none), read inside the writer's transaction."""

    @abstractmethod
    def insert(
        self, conn: Connection, stream_id: str, expected: int, at: datetime, events: Sequence[Event]
    ) -> list[int]:
        """Insert `events` as versions expected+1..; their positions, in that order."""

    @abstractmethod
    def advance(self, conn: Connection, advance: Advance) -> bool:
        """Apply `advance` to its session's row; False when there is no such row."""

    @abstractmethod
    def snapshot(self, conn: Connection, stream_id: str, pending: PendingSnapshot) -> None:
        """Write the snapshot, replacing one of the same version; keep only the newest."""

    def append_plain(
        self,
        conn: Connection,
        stream_id: str,
        expected: int,
        at: datetime,
        events: Sequence[Event],
        plan: Sequence[Advance],
        pending: PendingSnapshot | None,
    ) -> list[int] | None:
        """A whole plain exchange in a transaction of its own on `conn` (which is in none),
        or None, having changed nothing, to leave it to the general path."""
        return None


@dataclass(frozen=True, slots=True)
class PendingSnapshot:
    """A snapshot to write: the state as of `version`, asked for and stamped when written."""

    version: int
    state_version: int
    keep: int
    state: Callable[[], JsonObject]
    clock: Callable[[], datetime]


_VERSION = select(func.max(t.events.c.stream_version)).where(
    t.events.c.stream_id == bindparam("stream_id")
)
INSERT_EVENTS = insert(t.events).returning(t.events.c.position, sort_by_parameter_order=True)
_ADVANCE = (
    update(t.sessions)
    .where(t.sessions.c.session_id == bindparam("b_session_id"))
    .values(
        turns=t.sessions.c.turns + bindparam("b_turns"),
        updated_at=bindparam("b_at"),
        last_version=bindparam("b_version"),
    )
)


def insert_rows(
    conn: Connection, stream_id: str, expected: int, rows: list[dict[str, Any]]
) -> list[int]:
    """Insert event rows (column name to value) through Core; a clash is a conflict."""
    try:
        return [p for (p,) in conn.execute(INSERT_EVENTS, rows)]
    except IntegrityError as exc:  # a writer that raced past our version check
        raise ConcurrencyError(stream_id, expected, None) from exc


class CoreStatements(AppendStatements):
    def stream_version(self, conn: Connection, stream_id: str) -> int:
        return int(conn.execute(_VERSION, {"stream_id": stream_id}).scalar() or 0)

    def insert(
        self, conn: Connection, stream_id: str, expected: int, at: datetime, events: Sequence[Event]
    ) -> list[int]:
        rows = []
        for version, event in enumerate(events, expected + 1):
            event_type, schema_version, session_id, payload = mapper.encode(event)
            values = (stream_id, version, session_id, event_type, schema_version, at, payload)
            rows.append(dict(zip(_EVENT_COLUMNS, values, strict=True)))
        return insert_rows(conn, stream_id, expected, rows)

    def advance(self, conn: Connection, advance: Advance) -> bool:
        params = {
            "b_session_id": advance.session_id,
            "b_turns": advance.turns,
            "b_at": advance.at,
            "b_version": advance.last_version,
        }
        return conn.execute(_ADVANCE, params).rowcount == 1

    def snapshot(self, conn: Connection, stream_id: str, pending: PendingSnapshot) -> None:
        ours = t.snapshots.c.stream_id == stream_id
        conn.execute(delete(t.snapshots).where(ours, t.snapshots.c.version == pending.version))
        conn.execute(
            insert(t.snapshots).values(
                stream_id=stream_id,
                version=pending.version,
                state_version=pending.state_version,
                taken_at=pending.clock(),
                state=pending.state(),
            )
        )
        kept = select(t.snapshots.c.version).where(ours).order_by(t.snapshots.c.version.desc())
        oldest_kept = conn.execute(kept.offset(max(pending.keep, 1) - 1).limit(1)).scalar()
        if oldest_kept is not None:
            conn.execute(delete(t.snapshots).where(ours, t.snapshots.c.version < oldest_kept))


_SQLITE_INSERT = f"INSERT INTO events ({', '.join(_EVENT_COLUMNS)}) VALUES ({', '.join('?' * 7)})"
_SQLITE_VERSION = "SELECT max(stream_version) FROM events WHERE stream_id = ?"
_SQLITE_ADVANCE = (
    "UPDATE sessions SET turns = turns + ?, updated_at = ?, last_version = ? WHERE session_id = ?"
)
_SQLITE_SNAPSHOT = (
    "INSERT INTO snapshots (stream_id, version, state_version, taken_at, state)"
    " VALUES (?, ?, ?, ?, ?)"
)
_SQLITE_SNAPSHOT_DROP = "DELETE FROM snapshots WHERE stream_id = ? AND version = ?"
_SQLITE_KEPT = (
    "SELECT version FROM snapshots WHERE stream_id = ? ORDER BY version DESC LIMIT 1 OFFSET ?"
)
_SQLITE_SNAPSHOTS_DROP = "DELETE FROM snapshots WHERE stream_id = ? AND version < ?"


class SqliteStatements(AppendStatements):
    """Raw `sqlite3` calls on the writer's DBAPI connection (see the module docstring)."""

    def __init__(self, dialect: Dialect) -> None:
        self._datetime: Callable[[datetime], Any] = datetime_binder(dialect)
        self._json: Callable[[JsonObject], Any] = _binder(t.snapshots.c.state, dialect)

    @staticmethod
    def _driver(conn: Connection) -> sqlite3.Connection:
        driver = conn.connection.driver_connection
        assert isinstance(driver, sqlite3.Connection)
        return driver

    def stream_version(self, conn: Connection, stream_id: str) -> int:
        return _version(self._driver(conn), stream_id)

    def insert(
        self, conn: Connection, stream_id: str, expected: int, at: datetime, events: Sequence[Event]
    ) -> list[int]:
        return _insert(self._driver(conn), stream_id, expected, self._datetime(at), events)

    def advance(self, conn: Connection, advance: Advance) -> bool:
        return _advance(self._driver(conn), advance, self._datetime(advance.at))

    def snapshot(self, conn: Connection, stream_id: str, pending: PendingSnapshot) -> None:
        driver, version = self._driver(conn), pending.version
        driver.execute(_SQLITE_SNAPSHOT_DROP, (stream_id, version))
        taken_at, state = self._datetime(pending.clock()), self._json(pending.state())
        driver.execute(
            _SQLITE_SNAPSHOT, (stream_id, version, pending.state_version, taken_at, state)
        )
        found = driver.execute(_SQLITE_KEPT, (stream_id, max(pending.keep, 1) - 1)).fetchone()
        if found is not None:
            driver.execute(_SQLITE_SNAPSHOTS_DROP, (stream_id, found[0]))

    def append_plain(
        self,
        conn: Connection,
        stream_id: str,
        expected: int,
        at: datetime,
        events: Sequence[Event],
        plan: Sequence[Advance],
        pending: PendingSnapshot | None,
    ) -> list[int] | None:
        driver, stamp = self._driver(conn), self._datetime(at)
        driver.execute("BEGIN IMMEDIATE")
        try:
            actual = _version(driver, stream_id)
            if actual != expected:
                raise ConcurrencyError(stream_id, expected, actual)
            positions = _insert(driver, stream_id, expected, stamp, events)
            for a in plan:
                if not _advance(driver, a, stamp if a.at is at else self._datetime(a.at)):
                    driver.execute("ROLLBACK")
                    return None
            if pending is not None:
                self.snapshot(conn, stream_id, pending)
            driver.execute("COMMIT")
        except BaseException:
            if driver.in_transaction:
                driver.execute("ROLLBACK")
            raise
        return positions


def _version(driver: sqlite3.Connection, stream_id: str) -> int:
    (found,) = driver.execute(_SQLITE_VERSION, (stream_id,)).fetchone()
    return int(found or 0)


def _insert(
    driver: sqlite3.Connection, stream_id: str, expected: int, stamp: Any, events: Sequence[Event]
) -> list[int]:
    rows = []
    for version, event in enumerate(events, expected + 1):
        event_type, schema_version, session_id, payload = mapper.encode_json(event)
        rows.append((stream_id, version, session_id, event_type, schema_version, stamp, payload))
    try:
        driver.executemany(_SQLITE_INSERT, rows)
    except sqlite3.IntegrityError as exc:
        raise ConcurrencyError(stream_id, expected, None) from exc
    # AUTOINCREMENT gives each row the next position, and nobody else writes while we hold
    # the write lock: the rows took the positions up to the last one, one after another.
    (last,) = driver.execute("SELECT last_insert_rowid()").fetchone()
    return list(range(last - len(rows) + 1, last + 1))


def _advance(driver: sqlite3.Connection, advance: Advance, stamp: Any) -> bool:
    params = (advance.turns, stamp, advance.last_version, advance.session_id)
    return driver.execute(_SQLITE_ADVANCE, params).rowcount == 1


def datetime_binder(dialect: Dialect) -> Callable[[datetime], Any]:
    """How SQLAlchemy's DateTime(timezone=True) binds a datetime on this dialect."""
    return _binder(t.events.c.recorded_at, dialect)


def _binder(column: ColumnElement[Any], dialect: Dialect) -> Callable[[Any], Any]:
    """The bind processor of the column's SQLAlchemy type on this dialect."""
    process = column.type.dialect_impl(dialect).bind_processor(dialect)
    return process if process is not None else (lambda value: value)


def statements_for(dialect: Dialect) -> AppendStatements:
    """The raw path on `sqlite3`, Core everywhere else."""
    if dialect.name == "sqlite" and dialect.driver == "pysqlite":
        return SqliteStatements(dialect)
    return CoreStatements()

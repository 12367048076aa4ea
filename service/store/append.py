"""The append hot path: the three statements a turn exchange runs, built once per store.

A plain exchange reads its stream's version (under the write lock), inserts its events in
one multi-row INSERT, and advances its session's row (turns, clock, version) in one
UPDATE. Everything rarer (a lifecycle event's full projection, snapshots, imports) stays
in `sql.py` on SQLAlchemy Core, in the same transaction on the same writer connection.

`CoreStatements` is the path for PostgreSQL (and any other database): SQLAlchemy Core
statements built once, events inserted as one batch (`insertmanyvalues` with RETURNING).

`SqliteStatements` is for speed, and makes **raw `sqlite3` driver calls** on the DBAPI
connection under the store's writer, which SQLAlchemy opened, configured (PRAGMAs) and
began (BEGIN IMMEDIATE), and commits. Per exchange SQLAlchemy's statement building and
result handling cost about three times what SQLite itself takes, and on SQLite its
multi-row insert with ordered RETURNING falls back to one statement per row. The
`sqlite3` module keeps every statement prepared (its cache is keyed by the SQL text),
datetimes are bound with the very bind processor of the column's SQLAlchemy type, and a
payload is the JSON pydantic writes in one pass (`mapper.encode_json`): the same rows as
the Core path writes, the payload text without the blanks `json.dumps` puts in.
"""

from __future__ import annotations

import sqlite3
from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from datetime import datetime
from functools import lru_cache
from typing import Any

from sqlalchemy import Connection, Dialect, bindparam, func, insert, select, update
from sqlalchemy.exc import IntegrityError

from showme.schema.events import Event
from showme.service.store import mapper
from showme.service.store import tables as t
from showme.service.store.errors import ConcurrencyError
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
_ROWS_PER_INSERT = 128
"""7 x 128 bound values, under the 999 older SQLite builds allow in one statement."""


class AppendStatements(ABC):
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


@lru_cache(maxsize=_ROWS_PER_INSERT)
def _insert_sql(rows: int) -> str:
    one = "(" + ", ".join("?" * len(_EVENT_COLUMNS)) + ")"
    return (
        f"INSERT INTO events ({', '.join(_EVENT_COLUMNS)}) "
        f"VALUES {', '.join([one] * rows)} RETURNING position"
    )


_SQLITE_VERSION = "SELECT max(stream_version) FROM events WHERE stream_id = ?"
_SQLITE_ADVANCE = (
    "UPDATE sessions SET turns = turns + ?, updated_at = ?, last_version = ? WHERE session_id = ?"
)


class SqliteStatements(AppendStatements):
    """Raw `sqlite3` calls on the writer's DBAPI connection (see the module docstring)."""

    def __init__(self, dialect: Dialect) -> None:
        self._datetime: Callable[[datetime], Any] = _bind_processor(dialect)

    @staticmethod
    def _driver(conn: Connection) -> sqlite3.Connection:
        driver = conn.connection.driver_connection
        assert isinstance(driver, sqlite3.Connection)
        return driver

    def stream_version(self, conn: Connection, stream_id: str) -> int:
        (found,) = self._driver(conn).execute(_SQLITE_VERSION, (stream_id,)).fetchone()
        return int(found or 0)

    def insert(
        self, conn: Connection, stream_id: str, expected: int, at: datetime, events: Sequence[Event]
    ) -> list[int]:
        stamp = self._datetime(at)
        values: list[Any] = []
        for version, event in enumerate(events, expected + 1):
            event_type, schema_version, session_id, payload = mapper.encode_json(event)
            values += (stream_id, version, session_id, event_type, schema_version, stamp, payload)
        driver, width, positions = self._driver(conn), len(_EVENT_COLUMNS), []
        try:
            for start in range(0, len(events), _ROWS_PER_INSERT):
                chunk = values[start * width : (start + _ROWS_PER_INSERT) * width]
                found = driver.execute(_insert_sql(len(chunk) // width), chunk).fetchall()
                # RETURNING has no promised order; AUTOINCREMENT positions grow with each row.
                positions += sorted(p for (p,) in found)
        except sqlite3.IntegrityError as exc:
            raise ConcurrencyError(stream_id, expected, None) from exc
        return positions

    def advance(self, conn: Connection, advance: Advance) -> bool:
        params = (advance.turns, self._datetime(advance.at), advance.last_version)
        cursor = self._driver(conn).execute(_SQLITE_ADVANCE, (*params, advance.session_id))
        return cursor.rowcount == 1


def _bind_processor(dialect: Dialect) -> Callable[[datetime], Any]:
    """How SQLAlchemy's DateTime(timezone=True) binds a datetime on this dialect."""
    column_type = t.events.c.recorded_at.type.dialect_impl(dialect)
    process = column_type.bind_processor(dialect)
    return process if process is not None else (lambda value: value)


def statements_for(dialect: Dialect) -> AppendStatements:
    """The raw path on `sqlite3` with RETURNING (SQLite 3.35+), Core everywhere else."""
    pysqlite = dialect.name == "sqlite" and dialect.driver == "pysqlite"
    if pysqlite and sqlite3.sqlite_version_info >= (3, 35):
        return SqliteStatements(dialect)
    return CoreStatements()

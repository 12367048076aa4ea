"""The event store on SQLAlchemy 2.x Core: SQLite files and PostgreSQL.

Every write is one transaction on the store's writer connection (BEGIN IMMEDIATE on
SQLite), which is opened once and held: check the stream version, insert the events, fold
them into the sessions projection, and write a snapshot when the policy says so. Either
all of it commits or none of it. The statements of a plain exchange are built once in
`append.py`, which on SQLite makes raw `sqlite3` calls for speed (its docstring says
which and why); the rest is SQLAlchemy Core. Readers take pooled connections of their own.
"""

from __future__ import annotations

import sqlite3
import threading
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager, suppress
from datetime import datetime
from itertools import groupby
from typing import Any

from sqlalchemy import Connection, Engine, Row, insert, select, update
from sqlalchemy.exc import OperationalError

from showme.schema.events import Event
from showme.service.store import leases
from showme.service.store import tables as t
from showme.service.store.append import (
    AppendStatements,
    PendingSnapshot,
    insert_rows,
    statements_for,
)
from showme.service.store.engine import WRITER
from showme.service.store.errors import ConcurrencyError, DatabaseLockedError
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
from showme.service.store.projection import Placed, advances, project
from showme.service.store.rows import (
    READ_COLUMNS,
    decode_record,
    decode_row,
    row_values,
    session_summary,
    stored_record,
    stream_version_of,
    utc,
    utc_now,
)

Clock = Callable[[], datetime]


class SqlAlchemyEventStore(EventStore):
    def __init__(
        self,
        engine: Engine,
        *,
        policy: SnapshotPolicy | None = None,
        clock: Clock = utc_now,
        busy_timeout_s: float = 5.0,
        statements: AppendStatements | None = None,
    ) -> None:
        """`statements`: the append hot path; by default the fastest one for the engine."""
        self.engine = engine
        self.policy = policy or SnapshotPolicy()
        self._clock = clock
        self._busy_timeout_s = busy_timeout_s
        self._hot = statements or statements_for(engine.dialect)
        self._write_lock = threading.Lock()
        self._writer_conn: Connection | None = None

    # -- writing ---------------------------------------------------------------------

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
        now = self._clock()
        placed = [(expected_version + i, now, e) for i, e in enumerate(events, 1)]
        new_version = expected_version + len(events)
        pending = None
        if state is not None and self.policy.due(expected_version, new_version):
            pending = self._pending(new_version, state)
        plan = advances(placed)
        if plan is not None:
            with self._held() as conn:
                hot = self._hot.append_plain(
                    conn, stream_id, expected_version, now, events, plan, pending
                )
            if hot is not None:
                return hot
        with self._writer() as conn:
            self._check_version(conn, stream_id, expected_version)
            positions = self._hot.insert(conn, stream_id, expected_version, now, events)
            self._project(conn, stream_id, placed)
            if pending is not None:
                self._hot.snapshot(conn, stream_id, pending)
        return positions

    def import_records(self, records: Sequence[StoredRecord]) -> list[int]:
        decoded = [(r, decode_record(r)) for r in records]
        positions: list[int] = []
        with self._writer() as conn:
            for stream_id, group in groupby(decoded, key=lambda d: d[0].stream_id):
                items = list(group)
                first = items[0][0].stream_version - 1
                versions = [r.stream_version for r, _ in items]
                if versions != list(range(first + 1, first + 1 + len(items))):
                    raise ValueError(f"stream {stream_id!r}: versions not contiguous")
                self._check_version(conn, stream_id, first)
                rows = [row_values(r) for r, _ in items]
                positions += insert_rows(conn, stream_id, first, rows)
                placed = [(r.stream_version, r.recorded_at, e) for r, e in items]
                self._project(conn, stream_id, placed)
        return positions

    def save_snapshot(
        self, stream_id: str, version: int, state: JsonObject, *, state_version: int
    ) -> None:
        with self._writer() as conn:
            source = StateSource(state_version, lambda: state)
            self._hot.snapshot(conn, stream_id, self._pending(version, source))

    def _check_version(self, conn: Connection, stream_id: str, expected: int) -> None:
        actual = self._hot.stream_version(conn, stream_id)
        if actual != expected:
            raise ConcurrencyError(stream_id, expected, actual)

    def _project(self, conn: Connection, stream_id: str, placed: Sequence[Placed]) -> None:
        """Plain events advance their rows in one small UPDATE each; lifecycle events, and
        sessions without a row yet, take the full fold of `project`."""
        plan = advances(placed)
        if plan is not None:
            missing = {a.session_id for a in plan if not self._hot.advance(conn, a)}
            if not missing:
                return
            placed = [p for p in placed if p[2].session_id in missing]
        self._project_rows(conn, stream_id, placed)

    def _project_rows(self, conn: Connection, stream_id: str, placed: Sequence[Placed]) -> None:
        ids = sorted({event.session_id for _, _, event in placed})
        found = conn.execute(select(t.sessions).where(t.sessions.c.session_id.in_(ids))).all()
        rows: dict[str, SessionSummary | None] = dict.fromkeys(ids)
        rows.update({r.session_id: session_summary(r) for r in found})
        existing = {r.session_id for r in found}
        for version, at, event in placed:
            rows[event.session_id] = project(rows[event.session_id], stream_id, version, at, event)
        for session_id, summary in rows.items():
            assert summary is not None
            values = vars(summary)
            if session_id in existing:
                where = t.sessions.c.session_id == session_id
                conn.execute(update(t.sessions).where(where).values(values))
            else:
                conn.execute(insert(t.sessions).values(values))

    def _pending(self, version: int, state: StateSource) -> PendingSnapshot:
        return PendingSnapshot(
            version, state.state_version, self.policy.keep, state.dump, self._clock
        )

    # -- reading ---------------------------------------------------------------------

    def read(
        self, stream_id: str, *, after: int = 0, limit: int | None = None
    ) -> list[RecordedEvent]:
        query = (
            select(*READ_COLUMNS)
            .where(t.events.c.stream_id == stream_id, t.events.c.stream_version > after)
            .order_by(t.events.c.stream_version)
            .limit(limit)
        )
        return [decode_row(r) for r in self._rows(query)]

    def read_all(self, *, after: int = 0, limit: int | None = None) -> list[RecordedEvent]:
        query = (
            select(*READ_COLUMNS).where(t.events.c.position > after).order_by(t.events.c.position)
        )
        return [decode_row(r) for r in self._rows(query.limit(limit))]

    def read_records(
        self, *, stream_id: str | None = None, session_id: str | None = None
    ) -> list[StoredRecord]:
        query = select(t.events).order_by(t.events.c.position)
        if stream_id is not None:
            query = query.where(t.events.c.stream_id == stream_id)
        if session_id is not None:
            query = query.where(t.events.c.session_id == session_id)
        return [stored_record(r) for r in self._rows(query)]

    def session_events(self, session_id: str) -> list[RecordedEvent]:
        query = select(*READ_COLUMNS).where(t.events.c.session_id == session_id)
        return [decode_row(r) for r in self._rows(query.order_by(t.events.c.position))]

    def stream_version(self, stream_id: str) -> int:
        with self._reader() as conn:
            return stream_version_of(conn, stream_id)

    def latest_snapshot(self, stream_id: str) -> Snapshot | None:
        query = (
            select(t.snapshots)
            .where(t.snapshots.c.stream_id == stream_id)
            .order_by(t.snapshots.c.version.desc())
            .limit(1)
        )
        found = self._rows(query)
        if not found:
            return None
        r = found[0]
        return Snapshot(r.stream_id, r.version, r.state_version, r.state, utc(r.taken_at))

    def sessions(self, *, learner: str | None = None) -> list[SessionSummary]:
        query = select(t.sessions).order_by(t.sessions.c.started_at, t.sessions.c.session_id)
        if learner is not None:
            query = query.where(t.sessions.c.learner == learner)
        return [session_summary(r) for r in self._rows(query)]

    def session(self, session_id: str) -> SessionSummary | None:
        found = self._rows(select(t.sessions).where(t.sessions.c.session_id == session_id))
        return session_summary(found[0]) if found else None

    def claim_lease(self, name: str, holder: str, ttl_s: float) -> str | None:
        with self._writer() as conn:
            return leases.claim(conn, name, holder, ttl_s, self._clock())

    def release_lease(self, name: str, holder: str) -> None:
        with self._writer() as conn:
            leases.release(conn, name, holder)

    def lease_holder(self, name: str) -> str | None:
        with self._reader() as conn:
            return leases.live_holder(conn, name, self._clock())

    def close(self) -> None:
        with self._write_lock:
            self._drop_writer()
        self.engine.dispose()

    def migrate(self, upgrade: Callable[[Engine], object]) -> None:
        """Run `upgrade` (Alembic to head) with a locked database reported as such."""
        with self._translate_locks():
            upgrade(self.engine)

    # -- plumbing --------------------------------------------------------------------

    def _rows(self, query: Any) -> Sequence[Row[Any]]:
        with self._reader() as conn:
            return conn.execute(query).all()

    @contextmanager
    def _reader(self) -> Iterator[Connection]:
        with self._translate_locks(), self.engine.connect() as conn:
            yield conn

    @contextmanager
    def _writer(self) -> Iterator[Connection]:
        """One transaction on the held writer connection."""
        with self._held() as conn, conn.begin():
            yield conn

    @contextmanager
    def _held(self) -> Iterator[Connection]:
        """The writer connection, opened once and held, one thread at a time. A failure
        other than a version conflict drops it: the next write opens a new one."""
        with self._write_lock, self._translate_locks():
            if self._writer_conn is None:
                self._writer_conn = self.engine.connect().execution_options(**{WRITER: True})
            try:
                yield self._writer_conn
            except ConcurrencyError:
                raise
            except BaseException:
                self._drop_writer()
                raise

    def _drop_writer(self) -> None:
        if self._writer_conn is not None:
            conn, self._writer_conn = self._writer_conn, None
            with suppress(Exception):  # a broken connection is being thrown away
                conn.close()

    @contextmanager
    def _translate_locks(self) -> Iterator[None]:
        try:
            yield
        except (OperationalError, sqlite3.OperationalError) as exc:
            if not _is_lock_error(exc):
                raise
            url = self.engine.url.render_as_string(hide_password=True)
            raise DatabaseLockedError(
                f"database {url} is locked by another writer; gave up after the busy "
                f"timeout of {self._busy_timeout_s:g} s"
            ) from exc


def _is_lock_error(exc: OperationalError | sqlite3.OperationalError) -> bool:
    orig = exc.orig if isinstance(exc, OperationalError) else exc
    text = str(orig).lower()
    return "database is locked" in text or getattr(orig, "sqlstate", None) == "55P03"

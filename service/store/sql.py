"""The event store on SQLAlchemy 2.x Core: SQLite files and PostgreSQL, one code path.

Every write is one transaction on a writer connection (BEGIN IMMEDIATE on SQLite):
check the stream version, insert the events, fold them into the sessions projection,
and write a snapshot when the policy says so. Either all of it commits or none of it.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from datetime import datetime
from itertools import groupby
from typing import Any

from sqlalchemy import Connection, Engine, Row, delete, insert, select, update
from sqlalchemy.exc import IntegrityError, OperationalError

from showme.schema.events import Event
from showme.service.store import leases
from showme.service.store import tables as t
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
from showme.service.store.projection import project
from showme.service.store.rows import (
    READ_COLUMNS,
    decode_record,
    decode_row,
    record_of,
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
    ) -> None:
        self.engine = engine
        self.policy = policy or SnapshotPolicy()
        self._clock = clock
        self._busy_timeout_s = busy_timeout_s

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
        records = [
            record_of(stream_id, expected_version + i, now, e) for i, e in enumerate(events, 1)
        ]
        new_version = expected_version + len(records)
        with self._writer() as conn:
            self._check_version(conn, stream_id, expected_version)
            positions = self._insert(conn, stream_id, expected_version, records)
            self._project(conn, list(zip(records, events, strict=True)))
            if state is not None and self.policy.due(expected_version, new_version):
                self._put_snapshot(conn, stream_id, new_version, state())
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
                positions += self._insert(conn, stream_id, first, [r for r, _ in items])
                self._project(conn, items)
        return positions

    def save_snapshot(self, stream_id: str, version: int, state: JsonObject) -> None:
        with self._writer() as conn:
            self._put_snapshot(conn, stream_id, version, state)

    def _check_version(self, conn: Connection, stream_id: str, expected: int) -> None:
        actual = stream_version_of(conn, stream_id)
        if actual != expected:
            raise ConcurrencyError(stream_id, expected, actual)

    def _insert(
        self, conn: Connection, stream_id: str, expected: int, records: Sequence[StoredRecord]
    ) -> list[int]:
        rows = [row_values(r) for r in records]
        statement = insert(t.events).returning(t.events.c.position, sort_by_parameter_order=True)
        try:
            return [p for (p,) in conn.execute(statement, rows)]
        except IntegrityError as exc:  # a writer that raced past our version check
            raise ConcurrencyError(stream_id, expected, None) from exc

    def _project(self, conn: Connection, items: Sequence[tuple[StoredRecord, Event]]) -> None:
        ids = sorted({r.session_id for r, _ in items})
        found = conn.execute(select(t.sessions).where(t.sessions.c.session_id.in_(ids))).all()
        rows: dict[str, SessionSummary | None] = dict.fromkeys(ids)
        rows.update({r.session_id: session_summary(r) for r in found})
        existing = {r.session_id for r in found}
        for record, event in items:
            rows[record.session_id] = project(
                rows[record.session_id],
                record.stream_id,
                record.stream_version,
                record.recorded_at,
                event,
            )
        for session_id, summary in rows.items():
            assert summary is not None
            values = vars(summary)
            if session_id in existing:
                where = t.sessions.c.session_id == session_id
                conn.execute(update(t.sessions).where(where).values(values))
            else:
                conn.execute(insert(t.sessions).values(values))

    def _put_snapshot(
        self, conn: Connection, stream_id: str, version: int, state: JsonObject
    ) -> None:
        ours = t.snapshots.c.stream_id == stream_id
        conn.execute(delete(t.snapshots).where(ours, t.snapshots.c.version == version))
        conn.execute(
            insert(t.snapshots).values(
                stream_id=stream_id,
                version=version,
                state_version=self.policy.state_version,
                taken_at=self._clock(),
                state=state,
            )
        )
        kept = select(t.snapshots.c.version).where(ours).order_by(t.snapshots.c.version.desc())
        oldest_kept = conn.execute(kept.offset(max(self.policy.keep, 1) - 1).limit(1)).scalar()
        if oldest_kept is not None:
            conn.execute(delete(t.snapshots).where(ours, t.snapshots.c.version < oldest_kept))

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
        with (
            self._translate_locks(),
            self.engine.connect().execution_options(**{WRITER: True}) as conn,
            conn.begin(),
        ):
            yield conn

    @contextmanager
    def _translate_locks(self) -> Iterator[None]:
        try:
            yield
        except OperationalError as exc:
            if not _is_lock_error(exc):
                raise
            url = self.engine.url.render_as_string(hide_password=True)
            raise DatabaseLockedError(
                f"database {url} is locked by another writer; gave up after the busy "
                f"timeout of {self._busy_timeout_s:g} s"
            ) from exc


def _is_lock_error(exc: OperationalError) -> bool:
    text = str(exc.orig).lower()
    return "database is locked" in text or getattr(exc.orig, "sqlstate", None) == "55P03"

"""The event store on SQLAlchemy 2.x Core: SQLite files and PostgreSQL, one code path.

Every write is one transaction on a writer connection (BEGIN IMMEDIATE on SQLite):
check the stream version, insert the events, fold them into the sessions projection,
and write a snapshot when the policy says so. Either all of it commits or none of it.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from datetime import UTC, datetime
from itertools import groupby
from typing import Any

from sqlalchemy import (
    Connection,
    Engine,
    Row,
    Text,
    cast,
    delete,
    func,
    insert,
    select,
    update,
)
from sqlalchemy.exc import IntegrityError, OperationalError

from showme.schema.events import Event
from showme.service.store import mapper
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
from showme.service.store.tables import events, sessions, snapshots

Clock = Callable[[], datetime]

# Payloads are read as JSON text so pydantic parses them once, without json.loads first.
_READ_COLUMNS = (
    *(c for c in events.c if c.name != "payload"),
    cast(events.c.payload, Text).label("payload_text"),
)


def utc_now() -> datetime:
    return datetime.now(UTC)


def _utc(moment: datetime) -> datetime:
    """SQLite hands datetimes back naive; everything here is written in UTC."""
    return moment if moment.tzinfo is not None else moment.replace(tzinfo=UTC)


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
        events_: Sequence[Event],
        *,
        state: StateSource | None = None,
    ) -> list[int]:
        if not events_:
            return []
        now = self._clock()
        records = [
            _record(stream_id, expected_version + i, now, e) for i, e in enumerate(events_, 1)
        ]
        new_version = expected_version + len(records)
        with self._writer() as conn:
            self._check_version(conn, stream_id, expected_version)
            positions = self._insert(conn, stream_id, expected_version, records)
            self._project(conn, list(zip(records, events_, strict=True)))
            if state is not None and self.policy.due(expected_version, new_version):
                self._put_snapshot(conn, stream_id, new_version, state())
        return positions

    def import_records(self, records: Sequence[StoredRecord]) -> list[int]:
        decoded = [(r, self._decode_record(r)) for r in records]
        positions: list[int] = []
        with self._writer() as conn:
            for stream_id, group in groupby(decoded, key=lambda d: d[0].stream_id):
                items = list(group)
                first = items[0][0].stream_version - 1
                self._check_version(conn, stream_id, first)
                positions += self._insert(conn, stream_id, first, [r for r, _ in items])
                self._project(conn, items)
        return positions

    def save_snapshot(self, stream_id: str, version: int, state: JsonObject) -> None:
        with self._writer() as conn:
            self._put_snapshot(conn, stream_id, version, state)

    def _check_version(self, conn: Connection, stream_id: str, expected: int) -> None:
        actual = _stream_version(conn, stream_id)
        if actual != expected:
            raise ConcurrencyError(stream_id, expected, actual)

    def _insert(
        self, conn: Connection, stream_id: str, expected: int, records: Sequence[StoredRecord]
    ) -> list[int]:
        rows = [_row(r) for r in records]
        statement = insert(events).returning(events.c.position, sort_by_parameter_order=True)
        try:
            return [p for (p,) in conn.execute(statement, rows)]
        except IntegrityError as exc:  # a writer that raced past our version check
            raise ConcurrencyError(stream_id, expected, None) from exc

    def _project(self, conn: Connection, items: Sequence[tuple[StoredRecord, Event]]) -> None:
        ids = sorted({r.session_id for r, _ in items})
        found = conn.execute(select(sessions).where(sessions.c.session_id.in_(ids))).all()
        rows: dict[str, SessionSummary | None] = dict.fromkeys(ids)
        rows.update({r.session_id: _summary(r) for r in found})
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
                where = sessions.c.session_id == session_id
                conn.execute(update(sessions).where(where).values(values))
            else:
                conn.execute(insert(sessions).values(values))

    def _put_snapshot(
        self, conn: Connection, stream_id: str, version: int, state: JsonObject
    ) -> None:
        ours = snapshots.c.stream_id == stream_id
        conn.execute(delete(snapshots).where(ours, snapshots.c.version == version))
        conn.execute(
            insert(snapshots).values(
                stream_id=stream_id,
                version=version,
                state_version=self.policy.state_version,
                taken_at=self._clock(),
                state=state,
            )
        )
        kept = select(snapshots.c.version).where(ours).order_by(snapshots.c.version.desc())
        oldest_kept = conn.execute(kept.offset(max(self.policy.keep, 1) - 1).limit(1)).scalar()
        if oldest_kept is not None:
            conn.execute(delete(snapshots).where(ours, snapshots.c.version < oldest_kept))

    # -- reading ---------------------------------------------------------------------

    def read(
        self, stream_id: str, *, after: int = 0, limit: int | None = None
    ) -> list[RecordedEvent]:
        query = (
            select(*_READ_COLUMNS)
            .where(events.c.stream_id == stream_id, events.c.stream_version > after)
            .order_by(events.c.stream_version)
            .limit(limit)
        )
        return [self._decode_row(r) for r in self._rows(query)]

    def read_all(self, *, after: int = 0, limit: int | None = None) -> list[RecordedEvent]:
        query = select(*_READ_COLUMNS).where(events.c.position > after).order_by(events.c.position)
        return [self._decode_row(r) for r in self._rows(query.limit(limit))]

    def read_records(
        self, *, stream_id: str | None = None, session_id: str | None = None
    ) -> list[StoredRecord]:
        query = select(events).order_by(events.c.position)
        if stream_id is not None:
            query = query.where(events.c.stream_id == stream_id)
        if session_id is not None:
            query = query.where(events.c.session_id == session_id)
        return [_stored(r) for r in self._rows(query)]

    def session_events(self, session_id: str) -> list[RecordedEvent]:
        query = select(*_READ_COLUMNS).where(events.c.session_id == session_id)
        return [self._decode_row(r) for r in self._rows(query.order_by(events.c.position))]

    def stream_version(self, stream_id: str) -> int:
        with self._reader() as conn:
            return _stream_version(conn, stream_id)

    def latest_snapshot(self, stream_id: str) -> Snapshot | None:
        query = (
            select(snapshots)
            .where(snapshots.c.stream_id == stream_id)
            .order_by(snapshots.c.version.desc())
            .limit(1)
        )
        found = self._rows(query)
        if not found:
            return None
        r = found[0]
        return Snapshot(r.stream_id, r.version, r.state_version, r.state, _utc(r.taken_at))

    def sessions(self, *, learner: str | None = None) -> list[SessionSummary]:
        query = select(sessions).order_by(sessions.c.started_at, sessions.c.session_id)
        if learner is not None:
            query = query.where(sessions.c.learner == learner)
        return [_summary(r) for r in self._rows(query)]

    def session(self, session_id: str) -> SessionSummary | None:
        found = self._rows(select(sessions).where(sessions.c.session_id == session_id))
        return _summary(found[0]) if found else None

    def close(self) -> None:
        self.engine.dispose()

    # -- plumbing --------------------------------------------------------------------

    def _rows(self, query: Any) -> Sequence[Row[Any]]:
        with self._reader() as conn:
            return conn.execute(query).all()

    def _decode_row(self, row: Row[Any]) -> RecordedEvent:
        where = f"stream {row.stream_id!r} version {row.stream_version}"
        event = mapper.decode_json(
            row.type, row.schema_version, row.session_id, row.payload_text, where=where
        )
        return RecordedEvent(
            row.position, row.stream_id, row.stream_version, _utc(row.recorded_at), event
        )

    def _decode_record(self, r: StoredRecord) -> Event:
        where = f"stream {r.stream_id!r} version {r.stream_version}"
        return mapper.decode(r.type, r.schema_version, r.session_id, r.payload, where=where)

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


def _stream_version(conn: Connection, stream_id: str) -> int:
    query = select(func.max(events.c.stream_version)).where(events.c.stream_id == stream_id)
    return int(conn.execute(query).scalar() or 0)


def _record(stream_id: str, version: int, at: datetime, event: Event) -> StoredRecord:
    event_type, schema_version, session_id, payload = mapper.encode(event)
    return StoredRecord(stream_id, version, session_id, event_type, schema_version, at, payload)


def _row(r: StoredRecord) -> dict[str, Any]:
    return {
        "stream_id": r.stream_id,
        "stream_version": r.stream_version,
        "session_id": r.session_id,
        "type": r.type,
        "schema_version": r.schema_version,
        "recorded_at": r.recorded_at,
        "payload": r.payload,
    }


def _stored(row: Row[Any]) -> StoredRecord:
    return StoredRecord(
        row.stream_id,
        row.stream_version,
        row.session_id,
        row.type,
        row.schema_version,
        _utc(row.recorded_at),
        row.payload,
        row.position,
    )


def _summary(row: Row[Any]) -> SessionSummary:
    values = dict(row._mapping)
    for key in ("started_at", "updated_at", "finished_at"):
        if values[key] is not None:
            values[key] = _utc(values[key])
    return SessionSummary(**values)

"""Rows and records: how the store's tables map to the port's dataclasses.

Kept apart from `sql.py` so the store reads as transactions; everything here is a
plain conversion (plus the one query both reading and writing need).
"""

from __future__ import annotations

from datetime import UTC, datetime
from typing import Any

from sqlalchemy import Connection, Row, Text, cast, func, select

from showme.schema.events import Event
from showme.service.store import mapper
from showme.service.store.port import RecordedEvent, SessionSummary, StoredRecord
from showme.service.store.tables import events

# Payloads are read as JSON text so pydantic parses them once, without json.loads first.
READ_COLUMNS = (
    *(c for c in events.c if c.name != "payload"),
    cast(events.c.payload, Text).label("payload_text"),
)


def utc_now() -> datetime:
    return datetime.now(UTC)


def utc(moment: datetime) -> datetime:
    """SQLite hands datetimes back naive; everything here is written in UTC."""
    return moment if moment.tzinfo is not None else moment.replace(tzinfo=UTC)


def decode_row(row: Row[Any]) -> RecordedEvent:
    event = mapper.decode_json(
        row.type,
        row.schema_version,
        row.session_id,
        row.payload_text,
        where=lambda: f"stream {row.stream_id!r} version {row.stream_version}",
    )
    return RecordedEvent(
        row.position, row.stream_id, row.stream_version, utc(row.recorded_at), event
    )


def decode_record(r: StoredRecord) -> Event:
    where = f"stream {r.stream_id!r} version {r.stream_version}"
    return mapper.decode(r.type, r.schema_version, r.session_id, r.payload, where=where)


def stream_version_of(conn: Connection, stream_id: str) -> int:
    query = select(func.max(events.c.stream_version)).where(events.c.stream_id == stream_id)
    return int(conn.execute(query).scalar() or 0)


def record_of(stream_id: str, version: int, at: datetime, event: Event) -> StoredRecord:
    event_type, schema_version, session_id, payload = mapper.encode(event)
    return StoredRecord(stream_id, version, session_id, event_type, schema_version, at, payload)


def row_values(r: StoredRecord) -> dict[str, Any]:
    return {
        "stream_id": r.stream_id,
        "stream_version": r.stream_version,
        "session_id": r.session_id,
        "type": r.type,
        "schema_version": r.schema_version,
        "recorded_at": r.recorded_at,
        "payload": r.payload,
    }


def stored_record(row: Row[Any]) -> StoredRecord:
    return StoredRecord(
        row.stream_id,
        row.stream_version,
        row.session_id,
        row.type,
        row.schema_version,
        utc(row.recorded_at),
        row.payload,
        row.position,
    )


def session_summary(row: Row[Any]) -> SessionSummary:
    values = dict(row._mapping)
    for key in ("started_at", "updated_at", "finished_at"):
        if values[key] is not None:
            values[key] = utc(values[key])
    return SessionSummary(**values)

"""JSON Lines export and import: a log that moves to another machine and replays there.

A line is one stored event with its envelope, exactly as stored (an old schema version
stays old; whoever reads it upcasts). Import is all or nothing: every line is parsed
and decoded before anything is written, then everything goes in one transaction. The
first bad line is named by its number, and nothing is imported.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from datetime import datetime
from pathlib import Path
from typing import IO, Any

from showme.service.store import mapper
from showme.service.store.errors import ConcurrencyError, EventDecodeError, ImportFileError
from showme.service.store.port import Archive, StoredRecord

_FIELDS: dict[str, type] = {
    "stream_id": str,
    "stream_version": int,
    "session_id": str,
    "type": str,
    "schema_version": int,
    "recorded_at": str,
    "payload": dict,
}


def record_to_line(record: StoredRecord) -> str:
    line = {
        "position": record.position,
        "stream_id": record.stream_id,
        "stream_version": record.stream_version,
        "session_id": record.session_id,
        "type": record.type,
        "schema_version": record.schema_version,
        "recorded_at": record.recorded_at.isoformat(),
        "payload": record.payload,
    }
    return json.dumps(line, ensure_ascii=False, separators=(",", ":"))


def export_jsonl(
    store: Archive,
    out: IO[str],
    *,
    stream_id: str | None = None,
    session_id: str | None = None,
) -> int:
    """Write a stream's or a session's events to `out`, one per line; return how many."""
    if stream_id is None and session_id is None:
        raise ValueError("export needs a stream (learner) or a session")
    records = store.read_records(stream_id=stream_id, session_id=session_id)
    for record in records:
        out.write(record_to_line(record) + "\n")
    return len(records)


def parse_jsonl(lines: Iterable[str], source: str = "<input>") -> list[StoredRecord]:
    """Every line as a record, each decoded once to prove it reads; raise on the first bad one."""
    return [record for _, record in _numbered_records(lines, source)]


def _numbered_records(lines: Iterable[str], source: str) -> list[tuple[int, StoredRecord]]:
    records: list[tuple[int, StoredRecord]] = []
    last_version: dict[str, int] = {}
    for number, text in enumerate(lines, start=1):
        if not text.strip():
            continue
        record = _parse_line(text, source, number)
        previous = last_version.get(record.stream_id)
        if previous is not None and record.stream_version != previous + 1:
            raise ImportFileError(
                source,
                number,
                f"stream {record.stream_id!r} jumps from version "
                f"{previous} to {record.stream_version}",
            )
        last_version[record.stream_id] = record.stream_version
        records.append((number, record))
    return records


def _parse_line(text: str, source: str, number: int) -> StoredRecord:
    try:
        data: Any = json.loads(text)
    except json.JSONDecodeError as exc:
        reason = f"not JSON ({exc.msg} at column {exc.colno})"
        raise ImportFileError(source, number, reason) from exc
    if not isinstance(data, dict):
        raise ImportFileError(source, number, "not a JSON object")
    for field, kind in _FIELDS.items():
        if not isinstance(data.get(field), kind) or isinstance(data.get(field), bool):
            raise ImportFileError(source, number, f"field {field!r} missing or not {kind.__name__}")
    try:
        recorded_at = datetime.fromisoformat(data["recorded_at"])
        mapper.decode(
            data["type"], data["schema_version"], data["session_id"], data["payload"], where="event"
        )
    except (ValueError, EventDecodeError) as exc:
        raise ImportFileError(source, number, str(exc)) from exc
    return StoredRecord(
        stream_id=data["stream_id"],
        stream_version=data["stream_version"],
        session_id=data["session_id"],
        type=data["type"],
        schema_version=data["schema_version"],
        recorded_at=recorded_at,
        payload=data["payload"],
    )


def import_jsonl(store: Archive, path: Path) -> int:
    """Import a file written by `export_jsonl`, all or nothing; return how many events."""
    with path.open(encoding="utf-8") as lines:
        numbered = _numbered_records(lines, source=str(path))
    try:
        store.import_records([record for _, record in numbered])
    except ConcurrencyError as exc:
        line = next(n for n, r in numbered if r.stream_id == exc.stream_id)
        reason = (
            f"stream {exc.stream_id!r} starts at version {exc.expected_version + 1}, "
            f"but the database has it at version {exc.actual_version}"
        )
        raise ImportFileError(str(path), line, reason) from exc
    return len(numbered)

"""Plain `sqlite3` writing the rows the store writes: the floor `showme bench store`
measures the store's append against.

One transaction per exchange with the store's PRAGMAs: the exchange's event rows, its
session row's turns, clock and version, and a snapshot at the versions the store's
policy takes one (with the store's pruning). `write` encodes the events itself, with the
encoder the store uses (pydantic's one-pass JSON), since writing the rows of an exchange
means turning its events into JSON; `write(..., encoded=True)` takes the rows encoded
before any clock started: SQLite's own floor. What the store does beyond `write` (the
version check, positions read back, its plumbing) is its overhead.
"""

from __future__ import annotations

import json
import sqlite3
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from showme.schema.events import Event
from showme.service.store import StateSource, Synchronous, mapper, open_store
from showme.service.store.append import datetime_binder
from showme.service.store.rows import utc_now

_INSERT = (
    "INSERT INTO events (stream_id, stream_version, session_id, type, schema_version,"
    " recorded_at, payload) VALUES (?, ?, ?, ?, ?, ?, ?)"
)
_ADVANCE = (
    "UPDATE sessions SET turns = turns + ?, updated_at = ?, last_version = ? WHERE session_id = ?"
)
_SNAPSHOT = (
    "INSERT INTO snapshots (stream_id, version, state_version, taken_at, state)"
    " VALUES (?, ?, ?, ?, ?)"
)
_PRUNE = "DELETE FROM snapshots WHERE stream_id = ? AND version < ?"


@dataclass(frozen=True)
class PreparedExchange:
    version: int
    events: Sequence[Event]
    rows: list[tuple[Any, ...]]
    session_id: str
    turns: int
    last_version: int
    snapshot: StateSource | None


class PlainWriter:
    """One stream of one session, written from `start` on, in a migrated SQLite file."""

    def __init__(self, path: Path, sync: Synchronous, stream: str, start: Event) -> None:
        store = open_store(f"sqlite:///{path}", synchronous=sync)  # the schema, the first row
        store.append(stream, 0, [start])
        self.policy, self.stream = store.policy, stream
        self._stamp = datetime_binder(store.engine.dialect)
        store.close()
        self._conn = sqlite3.connect(path, isolation_level=None)
        for pragma in ("busy_timeout = 5000", "journal_mode = WAL", f"synchronous = {sync}"):
            self._conn.execute(f"PRAGMA {pragma}")
        self._kept: list[int] = []

    def prepare(
        self, version: int, events: Sequence[Event], state: StateSource
    ) -> PreparedExchange:
        """The exchange's rows, encoded, as versions version+1..."""
        rows = []
        for v, event in enumerate(events, version + 1):
            event_type, schema_version, session_id, payload = mapper.encode_json(event)
            rows.append((self.stream, v, session_id, event_type, schema_version, payload))
        turns = sum(e.type == "TurnExchanged" for e in events)
        last = version + len(events)
        due = self.policy.due(version, last)
        snapshot = state if due else None
        return PreparedExchange(version, events, rows, events[0].session_id, turns, last, snapshot)

    def write(self, exchange: PreparedExchange, *, encoded: bool = False) -> None:
        conn, now, stream = self._conn, self._stamp(utc_now()), self.stream
        if encoded:
            rows = [(*r[:5], now, r[5]) for r in exchange.rows]
        else:
            rows = []
            for v, event in enumerate(exchange.events, exchange.version + 1):
                event_type, schema_version, session_id, payload = mapper.encode_json(event)
                rows.append((stream, v, session_id, event_type, schema_version, now, payload))
        conn.execute("BEGIN IMMEDIATE")
        conn.executemany(_INSERT, rows)
        last = exchange.last_version
        conn.execute(_ADVANCE, (exchange.turns, now, last, exchange.session_id))
        if exchange.snapshot is not None:
            state, state_version = (
                json.dumps(exchange.snapshot.dump()),
                exchange.snapshot.state_version,
            )
            conn.execute(_SNAPSHOT, (self.stream, last, state_version, now, state))
            self._kept = [*self._kept, last][-max(self.policy.keep, 1) :]
            conn.execute(_PRUNE, (self.stream, self._kept[0]))
        conn.execute("COMMIT")

    def close(self) -> None:
        self._conn.close()

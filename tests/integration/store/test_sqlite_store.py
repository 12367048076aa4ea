"""The SQL adapter's contract on a SQLite file (WAL, BEGIN IMMEDIATE writers)."""

from __future__ import annotations

import json
import sqlite3
from collections.abc import Iterator
from contextlib import contextmanager
from datetime import UTC, datetime
from pathlib import Path

import pytest
from sql_contract import SqlContract
from stores import LEARNER, session_log
from synthetic import session_started

from showme.schema.events import SessionFinished
from showme.service.store import DatabaseLockedError, SqlAlchemyEventStore, open_store
from showme.service.store.append import CoreStatements, SqliteStatements
from showme.service.store.engine import create_store_engine, sqlite_path


def _dump(url: str) -> tuple[list[tuple[object, ...]], list[tuple[object, ...]]]:
    """Every event row (its payload as a JSON value) and every session row, as stored."""
    path = sqlite_path(url)
    assert path is not None
    with sqlite3.connect(path) as raw:
        rows = raw.execute("SELECT * FROM events ORDER BY position").fetchall()
        sessions = raw.execute("SELECT * FROM sessions ORDER BY session_id").fetchall()
    return [(*row[:-1], json.loads(row[-1])) for row in rows], sessions


class TestSqliteStore(SqlContract):
    @pytest.fixture
    def url(self, sqlite_url: str) -> str:
        return sqlite_url

    @pytest.mark.slow
    def test_the_raw_sqlite3_path_writes_the_rows_the_core_path_writes(
        self, tmp_path: Path
    ) -> None:
        log = session_log("s1", turns=300)  # 1501 events: more than one multi-row INSERT
        dumps = []
        for name, statements in (("core", CoreStatements()), ("raw", None)):
            url = f"sqlite:///{tmp_path / name}.db"
            open_store(url).close()  # migrated
            moment = datetime(2026, 12, 13, 17, 0, 0, 123456, tzinfo=UTC)
            store = SqlAlchemyEventStore(
                create_store_engine(url), clock=lambda m=moment: m, statements=statements
            )
            assert isinstance(store._hot, SqliteStatements) == (statements is None)
            store.append(LEARNER, 0, log[:1])
            store.append(LEARNER, 1, log[1:6])
            store.append(LEARNER, 6, log[6:])
            finished = SessionFinished(session_id="s2", reason="done")
            store.append("other", 0, [session_started("s2"), finished])
            assert [r.event for r in store.read(LEARNER)] == log
            store.close()
            dumps.append(_dump(url))
        assert dumps[0] == dumps[1]
        assert len(dumps[0][0]) == len(log) + 2 and dumps[0][1][0][7] == 300  # turns

    @contextmanager
    def hold_write_lock(self, url: str) -> Iterator[None]:
        path = sqlite_path(url)
        assert path is not None
        other = sqlite3.connect(path, isolation_level=None)
        other.execute("BEGIN IMMEDIATE")
        try:
            yield
        finally:
            other.execute("ROLLBACK")
            other.close()

    @pytest.mark.parametrize(("sync", "level"), [("FULL", 2), ("NORMAL", 1)])
    def test_every_connection_is_in_wal_with_the_chosen_sync_and_a_busy_timeout(
        self, url: str, sync: str, level: int
    ) -> None:
        store = open_store(url, synchronous=sync, busy_timeout_s=2.5)  # type: ignore[arg-type]
        with store.engine.connect() as conn:
            pragma = {
                name: conn.exec_driver_sql(f"PRAGMA {name}").scalar()
                for name in ("journal_mode", "synchronous", "busy_timeout")
            }
        assert pragma == {"journal_mode": "wal", "synchronous": level, "busy_timeout": 2500}
        store.close()

    def test_readers_go_on_while_another_process_holds_the_write_lock(self, url: str) -> None:
        store = open_store(url, busy_timeout_s=0.2)
        store.append("a", 0, [session_started("s1")])
        with self.hold_write_lock(url):
            assert store.stream_version("a") == 1 and len(store.read("a")) == 1
        store.close()

    def test_opening_a_database_another_process_holds_locked_fails_clearly(self, url: str) -> None:
        with self.hold_write_lock(url), pytest.raises(DatabaseLockedError, match=r"0\.3 s"):
            open_store(url, busy_timeout_s=0.3)

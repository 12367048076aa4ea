"""The store contract on a SQLite file (WAL, BEGIN IMMEDIATE writers)."""

from __future__ import annotations

import sqlite3
from collections.abc import Iterator
from contextlib import contextmanager

import pytest
from store_contract import StoreContract
from store_contract_io import IoContract

from showme.service.store import DatabaseLockedError, open_store
from showme.service.store.engine import sqlite_path
from showme.service.store.synthetic import session_started


class TestSqliteStore(StoreContract, IoContract):
    @pytest.fixture
    def url(self, sqlite_url: str) -> str:
        return sqlite_url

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

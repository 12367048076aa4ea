"""The store contract on a SQLite file (WAL, BEGIN IMMEDIATE writers)."""

from __future__ import annotations

import sqlite3
from collections.abc import Iterator
from contextlib import contextmanager

import pytest
from store_contract import StoreContract
from store_contract_io import IoContract

from showme.service.store.engine import sqlite_path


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

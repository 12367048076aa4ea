"""The SQL adapter's contract on PostgreSQL (`SHOWME_TEST_PG_URL`, started by `.ci/run`)."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

import pytest
from sql_contract import SqlContract
from sqlalchemy import create_engine, text


class TestPostgresStore(SqlContract):
    @pytest.fixture
    def url(self, postgres_url: str) -> str:
        return postgres_url

    @contextmanager
    def hold_write_lock(self, url: str) -> Iterator[None]:
        engine = create_engine(url)
        with engine.connect() as conn:
            conn.execute(text("LOCK TABLE events IN EXCLUSIVE MODE"))
            try:
                yield
            finally:
                conn.rollback()
        engine.dispose()

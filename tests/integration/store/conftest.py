"""Backends for the store contract: a SQLite file per test, and PostgreSQL when given.

PostgreSQL comes from `SHOWME_TEST_PG_URL` (`.ci/run` starts one and sets it). Without
it the PostgreSQL tests skip, except under CI (`CI=true`), where a missing server is a
failure: a green CI must mean both backends passed.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import pytest
from sqlalchemy import create_engine, text

PG_ENV = "SHOWME_TEST_PG_URL"


def postgres_url_or_skip() -> str:
    url = os.environ.get(PG_ENV)
    if url:
        return url
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(f"CI=true but {PG_ENV} is not set: .ci/run must start PostgreSQL")
    pytest.skip(f"{PG_ENV} not set (run .ci/run, or point it at a scratch PostgreSQL database)")


def reset_postgres(url: str) -> None:
    """Drop every table (alembic_version too) so each test starts from an empty database.

    Only in a database whose name says it is for tests: this wipes its public schema.
    """
    engine = create_engine(url)
    if "test" not in (engine.url.database or ""):
        pytest.fail(
            f"{PG_ENV} names database {engine.url.database!r}; the store tests wipe "
            "it, so its name must contain 'test'"
        )
    with engine.begin() as conn:
        conn.execute(text("DROP SCHEMA public CASCADE"))
        conn.execute(text("CREATE SCHEMA public"))
    engine.dispose()


@pytest.fixture
def sqlite_url(tmp_path: Path) -> str:
    return f"sqlite:///{tmp_path / 'showme.db'}"


@pytest.fixture
def postgres_url() -> Iterator[str]:
    url = postgres_url_or_skip()
    reset_postgres(url)
    yield url

"""Backends for the store contract: the memory store, a SQLite file per test, and
PostgreSQL when given.

`make_store` is the contract's one parameter: a factory of stores of one adapter
(`stores.StoreFactory`). PostgreSQL comes from `SHOWME_TEST_PG_URL` (`.ci/run` starts
one and sets it). Without it the PostgreSQL tests skip, except under CI (`CI=true`),
where a missing server is a failure: a green CI must mean every backend passed.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import pytest
from sqlalchemy import create_engine, make_url, text
from stores import StoreFactory

from showme.service.store import EventStore, SnapshotPolicy, open_store
from showme.service.store.memory import InMemoryEventStore

PG_ENV = "SHOWME_TEST_PG_URL"


def postgres_url_or_skip() -> str:
    url = os.environ.get(PG_ENV)
    if url:
        return worker_database(url)
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(f"CI=true but {PG_ENV} is not set: .ci/run must start PostgreSQL")
    pytest.skip(f"{PG_ENV} not set (run .ci/run, or point it at a scratch PostgreSQL database)")


def worker_database(url: str) -> str:
    """`url` itself, or under pytest-xdist a database of this worker's own beside it
    (`showme_test_gw0`, ...), made when missing: every test wipes its database, so two
    workers must never share one."""
    worker = os.environ.get("PYTEST_XDIST_WORKER")
    return database_beside(url, worker) if worker else url


def database_beside(url: str, suffix: str) -> str:
    """The database `<url's database>_<suffix>` on the same server, made when missing."""
    base = make_url(url)
    name = f"{base.database}_{suffix}"
    engine = create_engine(base, isolation_level="AUTOCOMMIT")
    with engine.connect() as conn:
        found = conn.execute(text("SELECT 1 FROM pg_database WHERE datname = :n"), {"n": name})
        if found.first() is None:
            conn.execute(text(f'CREATE DATABASE "{name}"'))
    engine.dispose()
    return base.set(database=name).render_as_string(hide_password=False)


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


class _Factory:
    def __init__(self, kind: str, folder: Path) -> None:
        self.kind, self._folder = kind, folder
        self.opened: list[EventStore] = []
        self._memory: dict[str, InMemoryEventStore] = {}
        self._urls: dict[str, str] = {}

    def __call__(self, name: str = "main", *, policy: SnapshotPolicy | None = None) -> EventStore:
        if self.kind == "memory":
            if name not in self._memory:
                self._memory[name] = InMemoryEventStore(policy)
                self.opened.append(self._memory[name])
            return self._memory[name]
        store = open_store(self._url(name), policy=policy)
        self.opened.append(store)
        return store

    def _url(self, name: str) -> str:
        if name not in self._urls:
            if self.kind == "sqlite":
                self._urls[name] = f"sqlite:///{self._folder / name}.db"
            else:
                url = postgres_url_or_skip()
                url = url if name == "main" else database_beside(url, name)
                reset_postgres(url)
                self._urls[name] = url
        return self._urls[name]


@pytest.fixture(params=["memory", "sqlite", "postgresql"])
def make_store(request: pytest.FixtureRequest, tmp_path: Path) -> Iterator[StoreFactory]:
    factory = _Factory(request.param, tmp_path)
    if factory.kind == "postgresql":
        factory._url("main")  # skip (or fail under CI) before the test starts
    yield factory
    for store in factory.opened:
        store.close()

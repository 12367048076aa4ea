"""The SQL adapter's own contract, beyond the port's (`test_store_contract.py`): what
only a database shows. A writer racing past the version check, rows this code cannot
read written behind its back, another client's write lock, and the migrations.

One subclass per database provides the `url` fixture and `hold_write_lock`, the one
thing that differs: how another client blocks writers.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Iterator
from contextlib import AbstractContextManager

import pytest
from alembic import command
from alembic.autogenerate import compare_metadata
from alembic.runtime.migration import MigrationContext
from sqlalchemy import create_engine, insert, inspect, text
from stores import LEARNER, session_log
from synthetic import session_started

from showme.migrations import alembic_config, current_revision, head_revision
from showme.schema.events import SessionFinished
from showme.service.store import (
    ConcurrencyError,
    DatabaseLockedError,
    NewerSchemaVersionError,
    SnapshotPolicy,
    SqlAlchemyEventStore,
    UnknownEventTypeError,
    open_store,
)
from showme.service.store.tables import events as events_table
from showme.service.store.tables import metadata


class SqlContract:
    @pytest.fixture
    def url(self) -> str:
        raise NotImplementedError

    def hold_write_lock(self, url: str) -> AbstractContextManager[None]:
        raise NotImplementedError

    @pytest.fixture
    def store(self, url: str) -> Iterator[SqlAlchemyEventStore]:
        store = open_store(url, policy=SnapshotPolicy(every=10))
        yield store
        store.close()

    # -- optimistic concurrency ------------------------------------------------------

    def test_a_writer_that_raced_past_the_version_check_still_conflicts(
        self, store: SqlAlchemyEventStore
    ) -> None:
        """Another transaction writes version 2 and commits while our append is under way.

        SQLite: our BEGIN IMMEDIATE waits for it, then the version check sees 2.
        PostgreSQL: our check sees 1, our insert waits on the unique index, then fails.
        Either way: a ConcurrencyError, and version 2 is the other writer's.
        """
        store.append(LEARNER, 0, session_log("s1", 0))
        other = store.engine.connect().execution_options(showme_writer=True)
        other.begin()
        other.execute(
            insert(events_table).values(
                stream_id=LEARNER,
                stream_version=2,
                session_id="other",
                type="SessionFinished",
                schema_version=1,
                recorded_at=store._clock(),
                payload={"reason": "other writer"},
            )
        )
        failures: list[Exception] = []

        def append() -> None:
            try:
                store.append(LEARNER, 1, [SessionFinished(session_id="s1", reason="ours")])
            except Exception as exc:
                failures.append(exc)

        ours = threading.Thread(target=append)
        ours.start()
        time.sleep(0.5)
        other.commit()
        other.close()
        ours.join()
        assert len(failures) == 1 and isinstance(failures[0], ConcurrencyError), failures
        assert [r.event.session_id for r in store.read(LEARNER)] == ["s1", "other"]

    # -- reading what this code cannot understand ------------------------------------

    def _write_raw(self, store: SqlAlchemyEventStore, event_type: str, version: int) -> None:
        with store.engine.begin() as conn:
            conn.execute(
                insert(events_table).values(
                    stream_id=LEARNER,
                    stream_version=1,
                    session_id="s1",
                    type=event_type,
                    schema_version=version,
                    recorded_at=store._clock(),
                    payload={"reason": "x"},
                )
            )

    def test_an_unknown_event_type_is_refused(self, store: SqlAlchemyEventStore) -> None:
        self._write_raw(store, "RobotExploded", 1)
        with pytest.raises(UnknownEventTypeError, match="version 1: unknown event type"):
            store.read(LEARNER)

    def test_a_schema_version_newer_than_the_code_is_refused(
        self, store: SqlAlchemyEventStore
    ) -> None:
        self._write_raw(store, "SessionFinished", 99)
        with pytest.raises(NewerSchemaVersionError, match="schema version 99, newer"):
            store.read(LEARNER)

    # -- locks -----------------------------------------------------------------------

    def test_a_locked_database_waits_for_the_busy_timeout_then_says_so(self, url: str) -> None:
        store = open_store(url, busy_timeout_s=0.5)
        with self.hold_write_lock(url):
            started = time.monotonic()
            with pytest.raises(DatabaseLockedError, match="locked by another writer") as caught:
                store.append(LEARNER, 0, session_log("s1", 0))
            waited = time.monotonic() - started
        assert 0.4 <= waited < 5, waited
        assert "\n" not in str(caught.value) and "0.5 s" in str(caught.value)
        store.append(LEARNER, 0, session_log("s1", 0))  # and works once the lock is gone
        store.close()

    # -- migrations ------------------------------------------------------------------

    def test_a_fresh_database_and_a_reopened_one_end_at_head(self, url: str) -> None:
        store = open_store(url)
        store.append(LEARNER, 0, [session_started("s1")])
        store.close()
        again = open_store(url)
        with again.engine.connect() as conn:
            assert current_revision(conn) == head_revision()
        assert again.stream_version(LEARNER) == 1
        again.close()

    def test_an_older_database_with_events_upgrades_and_keeps_them(self, url: str) -> None:
        command.upgrade(alembic_config(url=url), "0001")
        engine = create_engine(url)
        with engine.begin() as conn:
            assert "sessions" not in inspect(conn).get_table_names()
            conn.execute(
                text(
                    "INSERT INTO events (stream_id, stream_version, session_id, type,"
                    " schema_version, recorded_at, payload) VALUES ('a', 1, 's1',"
                    " 'SessionFinished', 1, '2026-01-01T00:00:00+00:00', :p)"
                ),
                {"p": '{"reason": "before the upgrade"}'},
            )
        engine.dispose()
        store = open_store(url)
        (recorded,) = store.read("a")
        assert recorded.event.reason == "before the upgrade"  # type: ignore[union-attr]
        assert store.latest_snapshot("a") is None
        store.close()

    def test_the_migrations_at_head_match_the_tables_the_store_queries(self, url: str) -> None:
        store = open_store(url)
        with store.engine.connect() as conn:
            differences = compare_metadata(MigrationContext.configure(conn), metadata)
        store.close()
        assert differences == []

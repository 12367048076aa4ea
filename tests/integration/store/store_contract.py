"""The event-store contract: every backend passes the same tests (one subclass each).

Written as given events / when / then. A subclass provides the `url` fixture and
`hold_write_lock`, the one thing that differs: how another client blocks writers.
"""

from __future__ import annotations

import random
import threading
import time
from collections.abc import Iterator
from contextlib import AbstractContextManager
from pathlib import Path

import pytest
from sqlalchemy import insert
from synthetic import (
    exchange,
    fold_beliefs,
    initial_beliefs,
    session_started,
)

from showme.schema.events import (
    Event,
    SessionFinished,
    SessionPaused,
    SessionResumed,
)
from showme.service.store import (
    ConcurrencyError,
    DatabaseLockedError,
    NewerSchemaVersionError,
    SnapshotPolicy,
    SqlAlchemyEventStore,
    StateSource,
    UnknownEventTypeError,
    open_store,
    resume,
)
from showme.service.store.tables import events as events_table

LEARNER = "learner/ada/connect4"
DATA = Path(__file__).parents[2] / "data" / "store"


def session_log(session_id: str, turns: int, seed: int = 0) -> list[Event]:
    rng = random.Random(seed)
    log: list[Event] = [session_started(session_id, learner="ada")]
    for turn in range(1, turns + 1):
        log += exchange(session_id, turn, rng)
    return log


class StoreContract:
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

    # -- append and read -------------------------------------------------------------

    def test_appended_events_read_back_equal_and_in_order(
        self, store: SqlAlchemyEventStore
    ) -> None:
        log = session_log("s1", turns=3)
        positions = store.append(LEARNER, 0, log[:1])
        positions += store.append(LEARNER, 1, log[1:])
        assert positions == sorted(positions) and len(set(positions)) == len(log)
        recorded = store.read(LEARNER)
        assert [r.event for r in recorded] == log
        assert [r.stream_version for r in recorded] == list(range(1, len(log) + 1))
        assert [r.position for r in recorded] == positions
        assert [r.stream_version for r in store.read(LEARNER, after=3, limit=2)] == [4, 5]
        assert store.stream_version(LEARNER) == len(log)
        assert store.stream_version("learner/nobody") == 0

    def test_read_all_interleaves_streams_by_global_position(
        self, store: SqlAlchemyEventStore
    ) -> None:
        store.append("a", 0, session_log("sa", 1)[:2])
        store.append("b", 0, session_log("sb", 1)[:1])
        store.append("a", 2, [SessionFinished(session_id="sa", reason="done")])
        everything = store.read_all()
        assert [(r.stream_id, r.stream_version) for r in everything] == [
            ("a", 1),
            ("a", 2),
            ("b", 1),
            ("a", 3),
        ]
        assert [r.stream_id for r in store.read_all(after=everything[1].position, limit=1)] == ["b"]

    # -- optimistic concurrency ------------------------------------------------------

    def test_a_stale_expected_version_is_a_clear_conflict(
        self, store: SqlAlchemyEventStore
    ) -> None:
        store.append(LEARNER, 0, session_log("s1", 0))
        with pytest.raises(ConcurrencyError, match=r"'learner/ada/connect4'.*expected version 0"):
            store.append(LEARNER, 0, session_log("s2", 0))
        assert store.stream_version(LEARNER) == 1

    def test_two_writers_on_one_learner_never_repeat_a_version(self, url: str) -> None:
        stores = [open_store(url) for _ in range(2)]
        stores[0].append(LEARNER, 0, session_log("s1", 0))
        outcomes: list[str] = []
        barrier = threading.Barrier(2)

        def write(store: SqlAlchemyEventStore, seed: int) -> None:
            rng = random.Random(seed)
            for turn in range(1, 16):
                barrier.wait()
                version = store.stream_version(LEARNER)
                try:
                    store.append(LEARNER, version, exchange("s1", turn, rng))
                    outcomes.append("ok")
                except ConcurrencyError as exc:
                    assert LEARNER in str(exc)
                    outcomes.append("conflict")

        threads = [threading.Thread(target=write, args=(s, i)) for i, s in enumerate(stores)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        versions = [r.stream_version for r in stores[0].read(LEARNER)]
        assert versions == list(range(1, len(versions) + 1))
        assert len(versions) == 1 + 5 * outcomes.count("ok")
        assert "conflict" in outcomes, "the barrier should have made some appends race"
        for s in stores:
            s.close()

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

    # -- snapshots -------------------------------------------------------------------

    def test_snapshot_plus_later_events_equals_the_full_fold(
        self, store: SqlAlchemyEventStore
    ) -> None:
        state, version, rng = initial_beliefs(), 0, random.Random(3)
        for turn in range(1, 8):
            batch = exchange("s1", turn, rng)
            for e in batch:
                state = fold_beliefs(state, e)
            snapshot_of = dict(state)
            source = StateSource(3, lambda s=snapshot_of: s)  # type: ignore[misc]
            store.append(LEARNER, version, batch, state=source)
            version += len(batch)
        snapshot = store.latest_snapshot(LEARNER)
        assert snapshot is not None and snapshot.version == 30 and snapshot.state_version == 3
        fold = {"initial": initial_beliefs(), "evolve": fold_beliefs, "load_state": dict}
        fold |= {"state_version": 3}  # the format the writer named
        fast = resume(store, LEARNER, **fold)  # type: ignore[arg-type]
        slow = resume(store, LEARNER, use_snapshot=False, **fold)  # type: ignore[arg-type]
        assert fast.snapshot_version == 30 and fast.events_folded == 5
        assert slow.snapshot_version is None and slow.events_folded == 35
        assert fast.state == slow.state == state and fast.version == slow.version == 35

    def test_a_snapshot_of_another_state_format_is_ignored(
        self, store: SqlAlchemyEventStore
    ) -> None:
        store.append(LEARNER, 0, exchange("s1", 1, random.Random(0)))
        store.save_snapshot(LEARNER, 5, {"format": "old"}, state_version=1)
        resumed = resume(
            store,
            LEARNER,
            initial=initial_beliefs(),
            evolve=fold_beliefs,
            load_state=dict,
            state_version=2,
        )
        assert resumed.snapshot_version is None and resumed.state["turns"] == 1

    def test_only_the_newest_snapshots_are_kept(self, store: SqlAlchemyEventStore) -> None:
        store.append(LEARNER, 0, exchange("s1", 1, random.Random(0)))
        for version in (1, 2, 3, 4):
            store.save_snapshot(LEARNER, version, {"v": version}, state_version=1)
        latest = store.latest_snapshot(LEARNER)
        assert latest is not None and latest.state == {"v": 4}

    # -- sessions projection ---------------------------------------------------------

    def test_the_sessions_projection_follows_the_log(self, store: SqlAlchemyEventStore) -> None:
        log = session_log("s1", turns=3)
        log += [SessionPaused(session_id="s1", reason="teacher left")]
        store.append(LEARNER, 0, log)
        (row,) = store.sessions(learner="ada")
        assert (row.status, row.turns, row.reason, row.game) == (
            "paused",
            3,
            "teacher left",
            "connect4",
        )
        store.append(
            LEARNER,
            len(log),
            [
                SessionResumed(session_id="s1", reason="teacher back"),
                *exchange("s1", 4, random.Random(9)),
                SessionFinished(session_id="s1", reason="nothing left to learn"),
            ],
        )
        row2 = store.session("s1")
        assert row2 is not None and (row2.status, row2.turns) == ("finished", 4)
        assert row2.finished_at is not None and row2.last_version == len(log) + 7
        assert store.sessions(learner="bob") == []

    def test_a_failed_append_changes_neither_log_nor_projection(
        self, store: SqlAlchemyEventStore
    ) -> None:
        store.append(LEARNER, 0, session_log("s1", turns=1))
        with pytest.raises(ConcurrencyError):
            store.append(LEARNER, 2, exchange("s1", 2, random.Random(1)))
        row = store.session("s1")
        assert row is not None and row.turns == 1 and store.stream_version(LEARNER) == 6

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

"""The store port's contract, written once and run on every adapter (`make_store`: the
memory store, SQLite, and PostgreSQL when `SHOWME_TEST_PG_URL` names one).

Written as given events / when / then, through the port alone: what an adapter does
inside (SQL's raced writers, its locks and migrations) is tested in `sql_contract.py`.
"""

from __future__ import annotations

import io
import json
import random
import threading
from pathlib import Path

import pytest
from stores import LEARNER, StoreFactory, session_log
from synthetic import exchange, fold_beliefs, initial_beliefs, session_started

from showme.schema.events import SessionFinished, SessionPaused, SessionResumed, TurnExchanged
from showme.service.store import (
    ConcurrencyError,
    EventStore,
    ImportFileError,
    SnapshotPolicy,
    StateSource,
    resume,
)
from showme.service.store.jsonl import export_jsonl, import_jsonl

DATA = Path(__file__).parents[2] / "data" / "store"
V0_FIXTURE = DATA / "turn_exchanged_v0.jsonl"


@pytest.fixture
def store(make_store: StoreFactory) -> EventStore:
    return make_store(policy=SnapshotPolicy(every=10))


# -- append and read -----------------------------------------------------------------


def test_appended_events_read_back_equal_and_in_order(store: EventStore) -> None:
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
    assert store.read("learner/nobody") == [] and store.append(LEARNER, 0, []) == []


def test_read_all_interleaves_streams_by_global_position(store: EventStore) -> None:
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


# -- optimistic concurrency ----------------------------------------------------------


def test_a_stale_expected_version_is_a_clear_conflict(store: EventStore) -> None:
    store.append(LEARNER, 0, session_log("s1", 0))
    with pytest.raises(ConcurrencyError, match=r"'learner/ada/connect4'.*expected version 0"):
        store.append(LEARNER, 0, session_log("s2", 0))
    with pytest.raises(ConcurrencyError, match="expected version 5"):
        store.append(LEARNER, 5, session_log("s2", 0))
    assert store.stream_version(LEARNER) == 1


def test_two_writers_on_one_learner_never_repeat_a_version(make_store: StoreFactory) -> None:
    stores = [make_store() for _ in range(2)]
    stores[0].append(LEARNER, 0, session_log("s1", 0))
    outcomes: list[str] = []
    barrier = threading.Barrier(2)

    def write(store: EventStore, seed: int) -> None:
        rng = random.Random(seed)
        for turn in range(1, 16):
            barrier.wait()
            version = store.stream_version(LEARNER)
            barrier.wait()  # both have read the same version: their appends race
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
    assert outcomes.count("ok") == outcomes.count("conflict") == 15  # one of each race wins
    row = stores[1].session("s1")
    assert row is not None and row.turns == outcomes.count("ok")


def test_a_failed_append_changes_neither_log_nor_projection(store: EventStore) -> None:
    store.append(LEARNER, 0, session_log("s1", turns=1))
    with pytest.raises(ConcurrencyError):
        store.append(LEARNER, 2, exchange("s1", 2, random.Random(1)))
    row = store.session("s1")
    assert row is not None and row.turns == 1 and store.stream_version(LEARNER) == 6


# -- snapshots -----------------------------------------------------------------------


def test_snapshot_plus_later_events_equals_the_full_fold(store: EventStore) -> None:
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


def test_a_snapshot_of_another_state_format_is_ignored(store: EventStore) -> None:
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


def test_the_newest_snapshot_is_the_one_read(store: EventStore) -> None:
    store.append(LEARNER, 0, exchange("s1", 1, random.Random(0)))
    for version in (1, 2, 4, 3):
        store.save_snapshot(LEARNER, version, {"v": version}, state_version=1)
    latest = store.latest_snapshot(LEARNER)
    assert latest is not None and latest.state == {"v": 4} and latest.version == 4
    store.save_snapshot(LEARNER, 4, {"v": "again"}, state_version=1)  # replaces its version
    again = store.latest_snapshot(LEARNER)
    assert again is not None and again.state == {"v": "again"}
    assert store.latest_snapshot("learner/nobody") is None


def test_a_snapshot_reads_back_as_json_whatever_its_writer_does_later(store: EventStore) -> None:
    store.append(LEARNER, 0, exchange("s1", 1, random.Random(0)))
    state = {"cells": (1, 2), "nested": {"k": [1]}}
    store.save_snapshot(LEARNER, 5, state, state_version=1)
    state["nested"]["k"].append(2)  # type: ignore[index]
    snapshot = store.latest_snapshot(LEARNER)
    assert snapshot is not None and snapshot.state == {"cells": [1, 2], "nested": {"k": [1]}}


# -- sessions projection -------------------------------------------------------------


def test_the_sessions_projection_follows_the_log(store: EventStore) -> None:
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
    assert store.sessions(learner="bob") == [] and store.session("nobody") is None


def test_a_session_s_events_are_its_own_in_order(store: EventStore) -> None:
    first, second = session_log("s1", turns=2), session_log("s2", turns=1, seed=4)
    store.append(LEARNER, 0, first)
    store.append("learner/bob/connect4", 0, second)
    store.append(LEARNER, len(first), [SessionFinished(session_id="s1", reason="done")])
    events = store.session_events("s1")
    assert [r.event for r in events] == [*first, SessionFinished(session_id="s1", reason="done")]
    assert [r.position for r in events] == sorted(r.position for r in events)
    assert [r.event for r in store.session_events("s2")] == second
    assert [r.session_id for r in store.sessions()] == ["s1", "s2"]


# -- rows as stored: upcasting, export and import ------------------------------------


def test_an_old_turn_exchanged_is_upcast_on_read_and_stored_unchanged(store: EventStore) -> None:
    assert import_jsonl(store, V0_FIXTURE) == 3
    turn = store.read(LEARNER)[1].event
    assert isinstance(turn, TurnExchanged) and turn.schema_version == 1
    assert turn.agent.formal == "RequestNewWinCondition()"
    assert turn.teacher.nl == "Here is one." and turn.timings == {"answer_s": 6.5}
    (stored,) = [r for r in store.read_records(stream_id=LEARNER) if r.type == "TurnExchanged"]
    assert stored.schema_version == 0 and "question" in stored.payload
    (row,) = store.sessions(learner="ada")
    assert (row.turns, row.status) == (1, "finished")


def _exported(store: EventStore) -> list[str]:
    rng = random.Random(5)
    store.append(LEARNER, 0, [session_started("s1", learner="ada")])
    store.append(LEARNER, 1, exchange("s1", 1, rng))
    store.append("learner/bob/connect4", 0, [session_started("s9", learner="bob")])
    out = io.StringIO()
    assert export_jsonl(store, out, stream_id=LEARNER) == 6
    return out.getvalue().splitlines()


def test_an_exported_learner_imports_elsewhere_unchanged(
    make_store: StoreFactory, tmp_path: Path
) -> None:
    source, target = make_store(), make_store("elsewhere")
    lines = _exported(source)
    positions = [r.position for r in source.read(LEARNER)]
    assert [json.loads(line)["position"] for line in lines] == positions
    (tmp_path / "log.jsonl").write_text("\n".join(lines) + "\n")
    assert import_jsonl(target, tmp_path / "log.jsonl") == 6
    assert [r.event for r in target.read(LEARNER)] == [r.event for r in source.read(LEARNER)]
    assert [r.recorded_at for r in target.read(LEARNER)] == [
        r.recorded_at for r in source.read(LEARNER)
    ]
    again = io.StringIO()
    assert export_jsonl(target, again, stream_id=LEARNER) == 6
    assert again.getvalue().splitlines() == lines
    session_only = io.StringIO()
    assert export_jsonl(source, session_only, session_id="s9") == 1


def test_a_corrupt_line_is_named_and_nothing_is_imported(
    make_store: StoreFactory, tmp_path: Path
) -> None:
    lines = _exported(make_store())
    lines[2] = lines[2][: len(lines[2]) // 2]
    (tmp_path / "bad.jsonl").write_text("\n".join(lines) + "\n")
    target = make_store("target")
    with pytest.raises(ImportFileError, match=r"bad.jsonl, line 3: not JSON"):
        import_jsonl(target, tmp_path / "bad.jsonl")
    assert target.read_all() == [] and target.sessions() == []


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (('"type":"TurnExchanged"', '"type":"TurnExploded"'), "unknown event type"),
        (('"schema_version":1', '"schema_version":7'), "newer than this code"),
        (('"stream_version":4', '"stream_version":9'), "jumps from version 3 to 9"),
    ],
)
def test_an_unreadable_line_is_refused_by_number(
    make_store: StoreFactory, tmp_path: Path, change: tuple[str, str], message: str
) -> None:
    lines = _exported(make_store())
    index = next(i for i, line in enumerate(lines) if change[0] in line and i >= 1)
    lines[index] = lines[index].replace(*change)
    (tmp_path / "odd.jsonl").write_text("\n".join(lines) + "\n")
    target = make_store("target")
    with pytest.raises(ImportFileError, match=f"line {index + 1}: .*{message}"):
        import_jsonl(target, tmp_path / "odd.jsonl")
    assert target.read_all() == []


def test_importing_onto_an_existing_learner_is_refused_whole(
    make_store: StoreFactory, tmp_path: Path
) -> None:
    store = make_store()
    lines = _exported(store)
    other = json.loads(lines[0]) | {"stream_id": "learner/cy/connect4"}
    other["payload"]["learner"] = "cy"
    lines.insert(0, json.dumps(other))
    (tmp_path / "both.jsonl").write_text("\n".join(lines) + "\n")
    events, sessions = store.read_all(), store.sessions()
    with pytest.raises(ImportFileError, match="line 2: stream 'learner/ada/connect4'"):
        import_jsonl(store, tmp_path / "both.jsonl")
    assert store.stream_version("learner/cy/connect4") == 0
    assert store.read_all() == events and store.sessions() == sessions

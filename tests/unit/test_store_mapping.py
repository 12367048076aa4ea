"""Pure parts of the store: URL resolution, the mapper, upcasting, the projection."""

from __future__ import annotations

import random
from datetime import UTC, datetime
from pathlib import Path

import pytest
from synthetic import exchange, session_started

from showme.clients.cli.main import main
from showme.schema.events import SessionFinished, TurnExchanged
from showme.service.store import (
    InvalidEventError,
    MissingUpcasterError,
    NewerSchemaVersionError,
    StoreError,
    UnknownEventTypeError,
    mapper,
    resolve_db_url,
)
from showme.service.store.memory import InMemoryEventStore
from showme.service.store.port import SessionSummary
from showme.service.store.projection import project


def test_the_db_url_comes_from_the_flag_then_the_environment_then_the_data_dir(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    env = {"SHOWME_DB": "postgresql+psycopg://u@h/db"}
    assert resolve_db_url("sqlite:///x.db", env) == "sqlite:///x.db"
    assert resolve_db_url(None, env) == "postgresql+psycopg://u@h/db"
    assert resolve_db_url(str(tmp_path / "a.db"), {}) == f"sqlite:///{tmp_path / 'a.db'}"
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path / "data"))
    default = resolve_db_url(None, {})
    assert default.startswith("sqlite:///") and default.endswith("showme/showme.db")


def test_dialogds_scratch_database_is_refused_anywhere_else_in_one_line(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """`--db memory:` outside dialogd became a SQLite file named `memory:` in the working
    folder; now it is refused with a hint, and nothing is written."""
    monkeypatch.chdir(tmp_path)
    with pytest.raises(StoreError, match="dialogd's scratch database"):
        resolve_db_url("memory:", {})
    argv = ["teach", "--game", "tictactoe", "--teacher", "sim", "--in-process", "--db", "memory:"]
    assert main(argv) == 2
    assert "showme: --db memory: is dialogd's scratch database" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_every_event_round_trips_through_the_mapper() -> None:
    for event in [session_started("s"), *exchange("s", 1, random.Random(0))]:
        event_type, version, session_id, payload = mapper.encode(event)
        assert {"type", "schema_version", "session_id"}.isdisjoint(payload)
        assert mapper.decode(event_type, version, session_id, payload, where="t") == event


def test_what_the_code_cannot_read_is_refused_with_a_typed_error() -> None:
    with pytest.raises(UnknownEventTypeError, match="row 7: unknown event type 'Nope'"):
        mapper.decode("Nope", 1, "s", {}, where="row 7")
    with pytest.raises(NewerSchemaVersionError, match=r"schema version 2, newer than .* 1"):
        mapper.decode("SessionFinished", 2, "s", {"reason": "x"}, where="row 7")
    with pytest.raises(MissingUpcasterError, match="SessionFinished v0 to v1"):
        mapper.decode("SessionFinished", 0, "s", {"reason": "x"}, where="row 7")


def test_upcasters_chain_from_any_older_version() -> None:
    turn = exchange("s", 1, random.Random(0))[0]
    assert isinstance(turn, TurnExchanged)
    _, _, _, v1 = mapper.encode(turn)
    v0 = {k: v for k, v in v1.items() if k not in ("agent", "teacher", "timings")}
    v0 |= {"question": v1["agent"], "answer": v1["teacher"]}
    decoded = mapper.decode("TurnExchanged", 0, "s", v0, where="t")
    assert decoded == turn.model_copy(update={"timings": {}})


def test_the_projection_counts_turns_and_closes_sessions() -> None:
    at = datetime(2026, 1, 1, tzinfo=UTC)
    row = project(None, "L", 1, at, session_started("s", learner="ada"))
    for e in exchange("s", 1, random.Random(0)):
        row = project(row, "L", 2, at, e)
    row = project(row, "L", 7, at, SessionFinished(session_id="s", reason="done"))
    assert (row.learner, row.turns, row.status, row.last_version) == ("ada", 1, "finished", 7)


def test_the_memory_store_rows_are_the_fold_of_its_log() -> None:
    """Plain appends advance a row (turns, clock, version) without `project`; after every
    append the rows must still be what folding the stored events with `project` gives."""
    store = InMemoryEventStore()
    rng = random.Random(3)
    version = 0
    for session in ("s1", "s2"):
        batches = [[session_started(session, learner="L")]]
        batches += [exchange(session, turn, rng) for turn in range(1, 5)]
        batches.append([SessionFinished(session_id=session, reason="done")])
        for batch in batches:
            store.append("L", version, batch)
            version += len(batch)
            folded: dict[str, SessionSummary | None] = {}
            for r in store.read("L"):
                sid = r.event.session_id
                folded[sid] = project(
                    folded.get(sid), "L", r.stream_version, r.recorded_at, r.event
                )
            assert {row.session_id: row for row in store.sessions()} == folded
    assert [row.turns for row in store.sessions()] == [4, 4]


def test_an_invalid_payload_is_refused_alike_from_a_dict_and_from_json_text() -> None:
    """Import decodes dicts, every read decodes JSON text: one refusal for both."""
    refusals = []
    for decode in (
        lambda: mapper.decode("SessionFinished", 1, "s1", {"reason": [1]}, where="row 3"),
        lambda: mapper.decode_json(
            "SessionFinished", 1, "s1", '{"reason":[1]}', where=lambda: "row 3"
        ),
    ):
        with pytest.raises(InvalidEventError) as caught:
            decode()
        refusals.append(str(caught.value))
    assert (
        refusals[0]
        == refusals[1]
        == ("row 3: SessionFinished v1 invalid at reason: Input should be a valid string")
    )

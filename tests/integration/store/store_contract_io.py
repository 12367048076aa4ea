"""The event-store contract, continued: migrations, upcasting, JSON Lines in and out."""

from __future__ import annotations

import io
import json
import random
from pathlib import Path

import pytest
from alembic import command
from alembic.autogenerate import compare_metadata
from alembic.runtime.migration import MigrationContext
from sqlalchemy import create_engine, inspect, text
from synthetic import exchange, session_started

from showme.migrations import alembic_config, current_revision, head_revision
from showme.schema.events import TurnExchanged
from showme.service.store import ImportFileError, open_store
from showme.service.store.jsonl import export_jsonl, import_jsonl
from showme.service.store.tables import metadata

LEARNER = "learner/ada/connect4"
V0_FIXTURE = Path(__file__).parents[2] / "data" / "store" / "turn_exchanged_v0.jsonl"


class IoContract:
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

    # -- upcasting -------------------------------------------------------------------

    def test_an_old_turn_exchanged_is_upcast_on_read_and_stored_unchanged(self, url: str) -> None:
        store = open_store(url)
        assert import_jsonl(store, V0_FIXTURE) == 3
        turn = store.read(LEARNER)[1].event
        assert isinstance(turn, TurnExchanged) and turn.schema_version == 1
        assert turn.agent.formal == "RequestNewWinCondition()"
        assert turn.teacher.nl == "Here is one." and turn.timings == {"answer_s": 6.5}
        (stored,) = [r for r in store.read_records(stream_id=LEARNER) if r.type == "TurnExchanged"]
        assert stored.schema_version == 0 and "question" in stored.payload
        (row,) = store.sessions(learner="ada")
        assert (row.turns, row.status) == (1, "finished")
        store.close()

    # -- JSON Lines ------------------------------------------------------------------

    def _exported(self, url: str) -> list[str]:
        store = open_store(url)
        rng = random.Random(5)
        store.append(LEARNER, 0, [session_started("s1", learner="ada")])
        store.append(LEARNER, 1, exchange("s1", 1, rng))
        store.append("learner/bob/connect4", 0, [session_started("s9", learner="bob")])
        out = io.StringIO()
        assert export_jsonl(store, out, stream_id=LEARNER) == 6
        store.close()
        return out.getvalue().splitlines()

    def test_an_exported_learner_imports_elsewhere_unchanged(
        self, url: str, tmp_path: Path
    ) -> None:
        lines = self._exported(url)
        target = open_store(f"sqlite:///{tmp_path / 'elsewhere.db'}")
        (tmp_path / "log.jsonl").write_text("\n".join(lines) + "\n")
        assert import_jsonl(target, tmp_path / "log.jsonl") == 6
        source = open_store(url)
        assert [r.event for r in target.read(LEARNER)] == [r.event for r in source.read(LEARNER)]
        session_only = io.StringIO()
        assert export_jsonl(source, session_only, session_id="s9") == 1
        source.close()
        target.close()

    def test_a_corrupt_line_is_named_and_nothing_is_imported(
        self, url: str, tmp_path: Path
    ) -> None:
        lines = self._exported(url)
        lines[2] = lines[2][: len(lines[2]) // 2]
        (tmp_path / "bad.jsonl").write_text("\n".join(lines) + "\n")
        target = open_store(f"sqlite:///{tmp_path / 'target.db'}")
        with pytest.raises(ImportFileError, match=r"bad.jsonl, line 3: not JSON"):
            import_jsonl(target, tmp_path / "bad.jsonl")
        assert target.read_all() == [] and target.sessions() == []
        target.close()

    @pytest.mark.parametrize(
        ("change", "message"),
        [
            (('"type":"TurnExchanged"', '"type":"TurnExploded"'), "unknown event type"),
            (('"schema_version":1', '"schema_version":7'), "newer than this code"),
            (('"stream_version":4', '"stream_version":9'), "jumps from version 3 to 9"),
        ],
    )
    def test_an_unreadable_line_is_refused_by_number(
        self, url: str, tmp_path: Path, change: tuple[str, str], message: str
    ) -> None:
        lines = self._exported(url)
        index = next(i for i, line in enumerate(lines) if change[0] in line and i >= 1)
        lines[index] = lines[index].replace(*change)
        (tmp_path / "odd.jsonl").write_text("\n".join(lines) + "\n")
        target = open_store(f"sqlite:///{tmp_path / 'target.db'}")
        with pytest.raises(ImportFileError, match=f"line {index + 1}: .*{message}"):
            import_jsonl(target, tmp_path / "odd.jsonl")
        assert target.read_all() == []
        target.close()

    def test_importing_onto_an_existing_learner_is_refused_whole(
        self, url: str, tmp_path: Path
    ) -> None:
        lines = self._exported(url)
        other = json.loads(lines[0]) | {"stream_id": "learner/cy/connect4"}
        other["payload"]["learner"] = "cy"
        lines.insert(0, json.dumps(other))
        (tmp_path / "both.jsonl").write_text("\n".join(lines) + "\n")
        store = open_store(url)
        with pytest.raises(ImportFileError, match="line 2: stream 'learner/ada/connect4'"):
            import_jsonl(store, tmp_path / "both.jsonl")
        assert store.stream_version("learner/cy/connect4") == 0
        store.close()

"""Learners live in a real SQLite file across sessions and commands."""

import json
from pathlib import Path

import pytest

from showme.clients.cli import main
from showme.clients.cli.learners import teach_learner
from showme.clients.evaluation.measure import knowledge_report
from showme.clients.evaluation.sessions import local_engine, run_session
from showme.schema.events import SessionPaused, SessionStarted
from showme.schema.keys import DEFAULT_IDENTITY
from showme.schema.wire import SessionInfo, StartSession
from showme.service.knowledge.learner import replay
from showme.service.sessions.learners import load_learner
from showme.service.store import open_store


@pytest.mark.slow
def test_a_second_session_starts_from_everything_learned_before(tmp_path: Path) -> None:
    db = f"sqlite:///{tmp_path / 'ada.db'}"
    first = teach_learner("ada", "connect4", "semi-random", 3, db=db, max_turns=3)
    assert knowledge_report(first.state)["coverage"] < 1.0
    rules_before = len(first.state.rules)
    second = teach_learner("ada", "connect4", "best", 3, db=db)
    assert len(second.state.rules) >= rules_before
    assert knowledge_report(second.state)["full_knowledge"]
    assert second.state.sessions == 2
    fresh = run_session("connect4", "best", 3)
    assert second.question_turns < fresh.question_turns  # it did not start over


@pytest.mark.slow
def test_snapshot_and_full_fold_agree_on_a_real_learner(tmp_path: Path) -> None:
    db = f"sqlite:///{tmp_path / 'long.db'}"
    teach_learner("bo", "connect4", "semi-random", 1, db=db, p_u=0.01, max_turns=400)
    store = open_store(db)
    with_snapshot = load_learner(store, "bo")
    without = replay(r.event for r in store.read("bo"))
    assert store.latest_snapshot("bo") is not None
    assert with_snapshot == without and with_snapshot.version == store.stream_version("bo")
    store.close()


@pytest.mark.slow
def test_export_import_replay_and_show_commands(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    db = str(tmp_path / "cli.db")
    assert (
        main(
            [
                "teach",
                "--in-process",
                "--game",
                "tictactoe",
                "--learner",
                "cy",
                "--db",
                db,
                "--json",
            ]
        )
        == 0
    )
    capsys.readouterr()
    assert main(["sessions", "--db", db, "--json"]) == 0
    sessions = json.loads(capsys.readouterr().out)
    assert [s["learner"] for s in sessions] == ["cy"] and sessions[0]["status"] == "finished"
    assert main(["show", sessions[0]["session_id"], "--db", db, "--json"]) == 0
    shown = json.loads(capsys.readouterr().out)
    assert shown["turns"][0]["agent"]["formal"] == "Start()" and "beliefs" in shown["turns"][-1]
    log = tmp_path / "cy.jsonl"
    assert main(["export", "--learner", "cy", "--db", db, "-o", str(log)]) == 0
    capsys.readouterr()
    assert main(["replay", str(log), "--json"]) == 0
    (result,) = json.loads(capsys.readouterr().out)
    assert result["stream"] == "cy" and result["divergence"] is None
    other = str(tmp_path / "other.db")
    assert main(["import", str(log), "--db", other]) == 0
    assert main(["show", "no-such-session", "--db", other]) == 2
    assert "no session 'no-such-session'" in capsys.readouterr().err


@pytest.mark.slow
def test_a_corrupt_log_is_refused_by_line_and_nothing_imported(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    db = str(tmp_path / "x.db")
    teach_learner("di", "tictactoe", "best", 1, db=db)
    log = tmp_path / "di.jsonl"
    assert main(["export", "--learner", "di", "--db", db, "-o", str(log)]) == 0
    lines = log.read_text().splitlines()
    lines[3] = lines[3][:40]
    log.write_text("\n".join(lines) + "\n")
    fresh = str(tmp_path / "fresh.db")
    assert main(["import", str(log), "--db", fresh]) == 2
    assert "line 4" in capsys.readouterr().err
    store = open_store(f"sqlite:///{fresh}")
    assert store.sessions() == []
    store.close()


@pytest.mark.slow
def test_sessions_says_whose_each_learner_is(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A learner belongs to the identity that started its first session; one taught in this
    process belongs to the default identity, `local`. The listing says which, and a later
    session by the owner keeps it."""
    db = f"sqlite:///{tmp_path / 'owners.db'}"
    store = open_store(db)
    try:
        engine = local_engine(store)
        start = StartSession(
            learner="bee", game="tictactoe", policy="best", seed=1, session_id="bee-1"
        )
        assert isinstance(engine.handle(start, caller="teacher-ada"), SessionInfo)
        again = start.model_copy(update={"seed": 2, "session_id": "bee-2"})
        assert isinstance(engine.handle(again, caller="teacher-ada"), SessionInfo)
        run_session("tictactoe", "best", 1, learner="cat", store=store)
    finally:
        store.close()
    capsys.readouterr()
    assert main(["sessions", "--db", db, "--json"]) == 0
    listed = json.loads(capsys.readouterr().out)
    assert [(s["learner"], s["owner"]) for s in listed] == [
        ("bee", "teacher-ada"),
        ("bee", "teacher-ada"),
        ("cat", DEFAULT_IDENTITY),
    ]
    assert main(["sessions", "--db", db]) == 0
    table = capsys.readouterr().out
    assert "owner" in table and "teacher-ada" in table and DEFAULT_IDENTITY == "local"


def test_sessions_shows_a_stored_reason_harmlessly(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A reason that reached the store unchecked (an imported log) cannot clear the
    terminal or restyle the table of `showme sessions`."""
    db = f"sqlite:///{tmp_path / 'raw.db'}"
    store = open_store(db)
    started = SessionStarted(session_id="s1", learner="raw", game="connect4", policy="best", seed=0)
    paused = SessionPaused(session_id="s1", reason="\x1b[2J\x1b[Hgone [blink]away")
    store.append("raw", 0, [started, paused])
    store.close()
    assert main(["sessions", "--db", db]) == 0
    out = capsys.readouterr().out
    assert "\x1b" not in out
    assert "\\x1b[2J" in out and "[blink]away" in out

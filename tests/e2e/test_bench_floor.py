"""The floor `showme bench turn` measures its turns against: a real second process on
Zenoh and real commits in a WAL file at synchronous=FULL, of the bench's own dialog."""

from __future__ import annotations

import sqlite3
import subprocess
from pathlib import Path

from showme.clients.bench.floor import Committer, Floor, decide_dialog, fair_start
from showme.clients.evaluation.sessions import local_engine
from showme.clients.simulated.teacher import SimulatedTeacher
from showme.schema.events import TurnExchanged
from showme.schema.game import CONNECT4
from showme.schema.wire import StartSession
from showme.service.sessions.local import open_locally, teach_locally
from showme.stack import showme_cmd

START = StartSession(learner="bench-best-1", game="connect4", policy="best", seed=1)


def test_the_floor_commits_the_sessions_rows_inside_a_round_trip(tmp_path: Path) -> None:
    engine = local_engine()
    info = open_locally(engine, START)
    teach_locally(engine, info.session_id, SimulatedTeacher(CONNECT4, seed=1, noise=0.0))
    taught = len(list(engine.store.read(START.learner)))
    dialog = decide_dialog(fair_start(START))
    assert 1 + sum(len(events) for _, events, _ in dialog.turns) == taught  # the very dialog
    committer = Committer(dialog, tmp_path)
    ms = [committer.commit() for _ in dialog.turns]
    with sqlite3.connect(tmp_path / "floor.db") as conn:
        (rows,) = conn.execute("SELECT count(*) FROM events").fetchone()
        (mode,) = conn.execute("PRAGMA journal_mode").fetchone()
        (turns,) = conn.execute("SELECT turns FROM sessions").fetchone()
    committer.close()
    assert rows == taught and mode == "wal" and min(ms) > 0
    exchanged = sum(isinstance(e, TurnExchanged) for _, events, _ in dialog.turns for e in events)
    assert turns == exchanged  # the session's row advanced with every turn
    with Floor(START) as floor:
        floor.chunk(turns=3)
        figures = floor.figures()
    assert figures["floor_samples"] == 3
    assert min(figures["floor_ms"], figures["floor_zenoh_ms"], figures["floor_sqlite_ms"]) > 0
    assert figures["question_bytes"] > figures["answer_bytes"] > 0


def test_bench_turn_refuses_no_sessions_in_one_line() -> None:
    done = subprocess.run(
        showme_cmd("bench", "turn", "--sessions", "0"), capture_output=True, text=True
    )
    assert done.returncode == 2
    assert done.stderr.strip().splitlines() == [
        "showme bench turn: --sessions must be 1 or more, --visual-sessions 0 or more"
    ]

"""A game killed mid-way (SIGKILL, a real SQLite file) is taken up at its last committed
move and ends exactly as the same game played without a break."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from showme.clients.cli import main
from showme.clients.evaluation.sessions import run_session
from showme.schema.events import GameEnded, GameStarted, MovePlayed
from showme.service.store import open_store


def _taught(db: Path) -> None:
    store = open_store(f"sqlite:///{db}")
    try:
        run_session("connect4", "best", 1, learner="bo", store=store)
    finally:
        store.close()


def _events(db: Path, kind: type) -> list:  # type: ignore[type-arg]
    store = open_store(f"sqlite:///{db}")
    try:
        return [r.event for r in store.read("bo") if isinstance(r.event, kind)]
    finally:
        store.close()


PLAY = ["play", "--learner", "bo", "--opponent", "reference", "--games", "1", "--depth", "6"]


@pytest.mark.slow
def test_a_killed_game_resumes_at_its_last_committed_move(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    broken, whole = tmp_path / "broken.db", tmp_path / "whole.db"
    _taught(broken)
    _taught(whole)
    command = [sys.executable, "-m", "showme.clients.cli", *PLAY, "--db", str(broken), "--json"]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 60
        while len(_events(broken, MovePlayed)) < 6:
            assert process.poll() is None, "the game ended before it could be killed"
            assert time.monotonic() < deadline
            time.sleep(0.02)
        process.send_signal(signal.SIGKILL)
    finally:
        process.wait()
    committed = _events(broken, MovePlayed)
    assert not _events(broken, GameEnded)
    assert main([*PLAY, "--db", str(broken), "--json"]) == 0
    resumed = json.loads(capsys.readouterr().out)["records"][0]
    assert resumed["moves"][: len(committed)] == [m.cell % 7 for m in committed]
    assert len(_events(broken, GameStarted)) == 1 and len(_events(broken, GameEnded)) == 1
    assert [m.ply for m in _events(broken, MovePlayed)] == list(range(len(resumed["moves"])))
    assert main([*PLAY, "--db", str(whole), "--json"]) == 0
    uninterrupted = json.loads(capsys.readouterr().out)["records"][0]
    assert resumed == uninterrupted

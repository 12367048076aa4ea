"""`showme teach --learner` killed with SIGKILL mid-dialog, many times, at random points:
nothing committed is lost, no exchange is half written, and the session resumes."""

import json
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

from showme.schema.events import SessionResumed
from showme.service.dialog.replay import check_log
from showme.service.store import open_store

TEACH = [
    sys.executable,
    "-m",
    "showme.clients.cli",
    "teach",
    "--in-process",
    "--game",
    "connect4",
    "--policy",
    "semi-random",
    "--seed",
    "5",
    "--learner",
    "kim",
    "--pu",
    "0.3",
    "--max-turns",
    "60",
    "--pace",
    "0.02",
    "--json",
]


def _stream(db: Path) -> list:  # type: ignore[type-arg]
    store = open_store(f"sqlite:///{db}")
    recorded = store.read("kim")
    store.close()
    assert [r.stream_version for r in recorded] == list(range(1, len(recorded) + 1))
    return [r.event for r in recorded]


def test_killed_teacher_sessions_lose_nothing_and_resume(tmp_path: Path) -> None:
    db = tmp_path / "kill.db"
    rng = random.Random(2026)
    before: list = []  # type: ignore[type-arg]
    kills = 0
    for _ in range(8):
        child = subprocess.Popen([*TEACH, "--db", str(db)], stdout=subprocess.DEVNULL)
        time.sleep(rng.uniform(0.6, 1.8))
        if child.poll() is not None:
            break  # it finished before we could kill it
        child.send_signal(signal.SIGKILL)
        child.wait()
        kills += 1
        events = _stream(db)
        assert events[: len(before)] == before, "a committed event was lost"
        assert check_log(events) is None, "a half exchange was committed"
        before = events
    assert kills >= 3
    done = subprocess.run([*TEACH, "--db", str(db)], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["turns"][-1]["agent"]["act"] == "Finish"
    events = _stream(db)
    assert events[: len(before)] == before
    assert check_log(events) is None
    assert any(isinstance(e, SessionResumed) for e in events)


def test_two_teachers_on_one_learner_one_gets_a_clear_conflict(tmp_path: Path) -> None:
    db = tmp_path / "two.db"
    slow = [*TEACH, "--db", str(db), "--pace", "0.05"]
    first = subprocess.Popen(slow, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    second = subprocess.Popen(slow, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    errors = [p.communicate(timeout=120)[1] for p in (first, second)]
    codes = sorted(p.returncode for p in (first, second))
    assert codes == [0, 2], errors
    message = next(e for e in errors if e.strip())
    assert "kim" in message and len(message.strip().splitlines()) == 1
    assert check_log(_stream(db)) is None  # _stream checks the versions are contiguous

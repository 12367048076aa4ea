"""`showme teach --learner` killed with SIGKILL mid-dialog, many times, at random points:
nothing committed is lost, no exchange is half written, and the session resumes."""

import contextlib
import json
import random
import signal
import sqlite3
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

from showme.schema.events import SessionResumed
from showme.service.dialog.replay import check_log
from showme.service.sessions.policy_file import shipped_policies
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


def _wait_for_a_commit(db: Path, had: int, child: subprocess.Popen[bytes]) -> None:
    """Until the child has committed past `had` events (or ended)."""
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and child.poll() is None:
        if db.exists():
            with contextlib.closing(sqlite3.connect(db)) as conn:
                try:
                    count = conn.execute("SELECT count(*) FROM events").fetchone()[0]
                except sqlite3.OperationalError:  # not migrated yet
                    count = 0
            if count > had:
                return
        time.sleep(0.02)


def test_killed_teacher_sessions_lose_nothing_and_resume(tmp_path: Path) -> None:
    db = tmp_path / "kill.db"
    rng = random.Random(2026)
    before: list = []  # type: ignore[type-arg]
    kills = 0
    for _ in range(8):
        child = subprocess.Popen([*TEACH, "--db", str(db)], stdout=subprocess.DEVNULL)
        _wait_for_a_commit(db, len(before), child)  # start-up is not part of the window
        time.sleep(rng.uniform(0.05, 0.8))
        if child.poll() is not None:
            break  # it finished before we could kill it
        child.send_signal(signal.SIGKILL)
        child.wait()
        kills += 1
        events = _stream(db)
        assert events[: len(before)] == before, "a committed event was lost"
        assert check_log(events, shipped_policies()) is None, "a half exchange was committed"
        before = events
    assert kills >= 3
    done = subprocess.run([*TEACH, "--db", str(db)], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["turns"][-1]["agent"]["act"] == "Finish"
    events = _stream(db)
    assert events[: len(before)] == before
    assert check_log(events, shipped_policies()) is None
    assert any(isinstance(e, SessionResumed) for e in events)


def _lease_taken(db: Path) -> bool:
    if not db.exists():
        return False
    with contextlib.closing(sqlite3.connect(db)) as conn:
        try:
            return conn.execute("SELECT count(*) FROM leases").fetchone()[0] > 0
        except sqlite3.OperationalError:  # not migrated yet
            return False


@contextlib.contextmanager
def _cpu_hog() -> Iterator[None]:
    """Both cores busy, as on a loaded CI machine."""
    hogs = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(2)]
    try:
        yield
    finally:
        for hog in hogs:
            hog.kill()
            hog.wait()


def test_two_writers_on_one_learner_the_later_always_loses(tmp_path: Path) -> None:
    """20 races under a CPU hog: the second `teach` starts while the first holds the
    learner; the second always gets the one-line conflict and writes nothing, the first
    always finishes its session. The first is frozen (SIGSTOP) while the second runs: a
    live holder that is merely slow, however slow, is never taken over."""
    slow = [*TEACH, "--max-turns", "8", "--pace", "0.05"]
    with _cpu_hog():
        for race in range(20):
            db = tmp_path / f"race-{race}.db"
            first = subprocess.Popen(
                [*slow, "--db", str(db)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
            )
            deadline = time.monotonic() + 60
            while not _lease_taken(db) and time.monotonic() < deadline:
                time.sleep(0.02)
            first.send_signal(signal.SIGSTOP)
            try:
                second = subprocess.run(
                    [*slow, "--db", str(db)], capture_output=True, text=True, timeout=120
                )
            finally:
                first.send_signal(signal.SIGCONT)
            out, err = first.communicate(timeout=120)
            assert first.returncode == 0, err
            assert json.loads(out)["turns"][-1]["agent"]["act"] == "Finish"
            assert second.returncode == 2, second.stderr
            assert "being taught by" in second.stderr
            assert len(second.stderr.strip().splitlines()) == 1
            events = _stream(db)
            assert sum(isinstance(e, SessionResumed) for e in events) == 0  # never taken over
            assert check_log(events, shipped_policies()) is None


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
    # _stream checks the versions are contiguous
    assert check_log(_stream(db), shipped_policies()) is None

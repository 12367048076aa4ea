"""Real processes on loopback: dialogd, robotd and teachers as a user starts them.

Every port is picked free, every wait is bounded, every process is stopped by its pid.
Daemon logs go to files in the test's tmp_path, printed when a test fails.
"""

from __future__ import annotations

import signal
import subprocess
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any, TypeVar

import pytest

from showme.bus import Bus, zenoh_config
from showme.clients.simulated.games import RecordedPlay
from showme.clients.simulated.sessions import PAPER_DEMONSTRATIONS, run_session
from showme.schema.game import CONNECT4
from showme.service.knowledge.learner import LearnerState
from showme.service.play.players import RandomPlayer
from showme.service.play.position import MoveRules
from showme.service.sessions.learners import load_learner
from showme.service.store import open_store
from showme.stack import Stack, dialogd_cmd, free_port, robotd_cmd, showme_cmd

T = TypeVar("T")
WAIT_S = 20.0


def until(check: Callable[[], T | None], timeout: float = WAIT_S, what: str = "") -> T:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = check()
        if value:
            return value
        time.sleep(0.05)
    raise AssertionError(f"timed out after {timeout:g} s waiting for {what or check}")


class Processes(Stack):
    def __init__(self, port: int, logs: Path) -> None:
        super().__init__(port)
        self.logs = logs

    def start(self, name: str, cmd: list[str]) -> subprocess.Popen[bytes]:
        log = (self.logs / f"{name}.log").open("ab")
        proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=log, stderr=log)
        self.procs.append(proc)
        return proc

    def dialogd(self, *extra: str) -> subprocess.Popen[bytes]:
        store = () if "--db" in extra else ("--db", "memory:")  # never the user's own database
        return self.start("dialogd", dialogd_cmd(self.port, *store, *extra))

    def robotd(self) -> subprocess.Popen[bytes]:
        return self.start("robotd", robotd_cmd(self.port, "--symbolic"))


def _interrupted(signum: int, frame: object) -> None:
    raise KeyboardInterrupt(f"signal {signum}")


def pytest_configure(config: Any) -> None:
    """A SIGTERM to pytest (a CI timeout, a `kill`) stops it as Ctrl-C does, so every
    fixture's teardown runs and stops the daemons it started; by default it ended the
    interpreter at once and left dialogd, robotd and the TLS router running."""
    signal.signal(signal.SIGTERM, _interrupted)


@pytest.fixture
def procs(tmp_path: Path, request: Any) -> Iterator[Processes]:
    stack = Processes(free_port(), tmp_path)
    yield stack
    stack.stop_all()
    if request.node.rep_call.failed if hasattr(request.node, "rep_call") else False:
        for log in tmp_path.glob("*.log"):
            print(f"--- {log.name}\n{log.read_text()}")


@pytest.hookimpl(wrapper=True)
def pytest_runtest_makereport(item: Any, call: Any) -> Any:
    report = yield
    if report.when == "call":
        item.rep_call = report
    return report


@pytest.fixture
def client(procs: Processes) -> Iterator[Bus]:
    # A peer: it is opened before dialogd listens, and a client would fail at open.
    bus = Bus.open(zenoh_config(connect=[procs.endpoint], mode="peer"))
    yield bus
    bus.close()


def export_and_replay(db: str, learner: str, out: Path) -> Path:
    """What a user runs on a recorded learner: `showme export`, then `showme replay`; the
    replay must reproduce every event. Returns the exported log."""
    log = out / f"{learner}.jsonl"
    export = subprocess.run(
        showme_cmd("export", "--learner", learner, "--db", db, "-o", str(log)),
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert export.returncode == 0, export.stderr
    replay = subprocess.run(
        showme_cmd("replay", str(log)), capture_output=True, text=True, timeout=120
    )
    assert replay.returncode == 0 and "reproduced exactly" in replay.stdout, (
        replay.stdout + replay.stderr
    )
    return log


def paper_learner_after_a_game(db: Path) -> LearnerState:
    """The paper's robot `ada` in `db`, after one game against a random player, so that the
    person moves first in the next (colours alternate by the learner's game count)."""
    store = open_store(f"sqlite:///{db}")
    try:
        run_session("connect4", "scripted", 0, script=PAPER_DEMONSTRATIONS, learner="ada",
                    store=store)  # fmt: skip
        rules = MoveRules(CONNECT4)
        RecordedPlay(store, "ada", CONNECT4, "random", RandomPlayer("r", rules), 2, 1).play(1)
        return load_learner(store, "ada")
    finally:
        store.close()

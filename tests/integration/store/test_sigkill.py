"""Kill a writer with SIGKILL at random points, many times: nothing acknowledged is lost.

After every kill the log is reopened and checked: every version the child acknowledged
(printed after its commit) is there, versions are 1..N without a gap, every exchange is
whole (a TurnExchanged followed by its four BeliefUpdated of the same turn), the
projection agrees with the log, and the snapshot plus later events equals the full fold.
"""

from __future__ import annotations

import os
import random
import select
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from appender_child import STREAM
from synthetic import fold_beliefs, initial_beliefs

from showme.schema.events import BeliefUpdated, SessionStarted, TurnExchanged
from showme.service.store import EventStore, RecordedEvent, open_store, resume

CHILD = Path(__file__).with_name("appender_child.py")
TOOLS = Path(__file__).resolve().parents[3] / "tools"  # the synthetic stand-ins
KILLS = 12


def _run_and_kill(url: str, delay: float, *, wait_for_first_commit: bool) -> list[int]:
    """Start the appender, SIGKILL it `delay` s later (after its first commit, if asked)."""
    child = subprocess.Popen(
        [sys.executable, str(CHILD), url],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONPATH": os.pathsep.join([str(CHILD.parent), str(TOOLS)])},
    )
    assert child.stdout is not None
    first: list[str] = []
    if wait_for_first_commit:
        ready, _, _ = select.select([child.stdout], [], [], 60)
        assert ready, "the appender committed nothing within 60 s"
        first.append(child.stdout.readline())
    time.sleep(delay)
    child.send_signal(signal.SIGKILL)
    out, err = child.communicate(timeout=30)
    assert child.returncode == -signal.SIGKILL, f"the child died before it was killed: {err}"
    return [int(line) for line in "".join([*first, out]).split()]


def _settled_log(store: EventStore) -> list[RecordedEvent]:
    """The log once the killed child's last transaction is settled. On PostgreSQL a COMMIT
    the child sent just before it died may still land on the server after the child is
    gone, between two of our reads; wait until the log stops growing."""
    recorded = store.read(STREAM)
    while True:
        time.sleep(0.1)
        again = store.read(STREAM)
        if len(again) == len(recorded):
            return again
        recorded = again


def _check_whole_exchanges(recorded: list[RecordedEvent]) -> None:
    i = 0
    while i < len(recorded):
        event = recorded[i].event
        if isinstance(event, SessionStarted):
            i += 1
            continue
        assert isinstance(event, TurnExchanged), f"version {i + 1} starts no exchange"
        updates = [r.event for r in recorded[i + 1 : i + 5]]
        assert len(updates) == 4, f"exchange at version {i + 1} is partial"
        assert all(isinstance(u, BeliefUpdated) and u.turn == event.turn for u in updates)
        i += 5


@pytest.mark.slow
@pytest.mark.parametrize("backend", ["sqlite_url", "postgres_url"])
def test_sigkill_at_random_points_loses_nothing_acknowledged(
    backend: str, request: pytest.FixtureRequest
) -> None:
    url: str = request.getfixturevalue(backend)
    rng = random.Random(20261213)
    acknowledged: list[int] = []
    for run in range(KILLS):
        # Most kills land among appends; every fourth may land in start-up or migrations.
        during_start_up = run % 4 == 3
        delay = rng.uniform(0.0, 0.8) if during_start_up else rng.uniform(0.0, 0.4)
        acks = _run_and_kill(url, delay, wait_for_first_commit=not during_start_up)
        assert during_start_up or len(acks) >= 1
        acknowledged += acks
        store = open_store(url)
        recorded = _settled_log(store)
        versions = [r.stream_version for r in recorded]
        assert versions == list(range(1, len(versions) + 1))
        assert set(acknowledged) <= set(versions), "an acknowledged batch was lost"
        _check_whole_exchanges(recorded)
        fold = {"initial": initial_beliefs(), "evolve": fold_beliefs, "load_state": dict}
        fast = resume(store, STREAM, **fold)  # type: ignore[arg-type]
        assert fast.state == resume(store, STREAM, use_snapshot=False, **fold).state  # type: ignore[arg-type]
        turns = sum(s.turns for s in store.sessions(learner="killed"))
        assert turns == sum(isinstance(r.event, TurnExchanged) for r in recorded)
        store.close()

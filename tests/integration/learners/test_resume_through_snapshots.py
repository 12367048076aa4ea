"""A learner taught for long is resumed from its latest snapshot, on every store.

The session engine commits real exchanges (a noisy teacher a learner never trusts, so the
dialog goes on); reading the learner back must start from a snapshot the commits wrote
and fold only the events after it, and give the state the whole log folds to.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from showme.clients.bench.store import PARAMS, start_command
from showme.clients.evaluation.sessions import local_engine
from showme.clients.simulated.teacher import SimulatedTeacher
from showme.schema.game import CONNECT4
from showme.schema.wire import AnswerQuestion
from showme.service.knowledge.learner import LearnerState, evolve
from showme.service.sessions.learners import resume_learner
from showme.service.sessions.local import open_locally
from showme.service.sessions.ports import CountingSessionIds
from showme.service.store import EventStore, SnapshotPolicy, open_store
from showme.service.store.memory import InMemoryEventStore

EVENTS = 700


def _teach(store: EventStore, learner: str, events: int) -> None:
    """Answer the learner's questions until its stream holds `events` events or more."""
    engine = local_engine(store, ids=CountingSessionIds(prefix=learner))
    opening = start_command(learner)
    session_id = open_locally(engine, opening).session_id
    teacher = SimulatedTeacher(CONNECT4, seed=7, noise=PARAMS["noise"])
    while store.stream_version(learner) < events:
        ask = engine.live[session_id].ask
        assert ask is not None
        reply = teacher.answer(ask)
        engine.handle(
            AnswerQuestion(correlation_id=ask.correlation_id, session_id=session_id, answer=reply)
        )


STORES: dict[str, Callable[[Path], EventStore]] = {
    "memory": lambda _: InMemoryEventStore(),
    "sqlite": lambda folder: open_store(f"sqlite:///{folder / 'learners.db'}"),
}


@pytest.mark.slow
@pytest.mark.parametrize("kind", sorted(STORES))
def test_a_long_learner_resumes_from_its_snapshot(kind: str, tmp_path: Path) -> None:
    store = STORES[kind](tmp_path)
    _teach(store, "ada", EVENTS)
    resumed = resume_learner(store, "ada")
    every = SnapshotPolicy().every  # both stores keep the default policy
    assert resumed.snapshot_version is not None, "the commits' snapshots were not used"
    assert resumed.version - resumed.snapshot_version == resumed.events_folded < every
    full = LearnerState()
    for item in store.read("ada"):
        full = evolve(full, item.event)
    assert resumed.state == full and resumed.version == full.version
    store.close()

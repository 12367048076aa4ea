"""`showme bench store`: the store's bench with the real learner plugged in.

Exchanges are real turn exchanges of the learning core with their belief updates: a
Connect Four learner taught by a noisy simulated teacher, with P_u so small that no belief
ever settles, so the dialog goes on for as long as the log needs to be (a robot taught for
a long time by someone it does not trust). The fold is the real `evolve`; snapshots are
`state_to_json`.
"""

from __future__ import annotations

import random
from collections.abc import Iterator
from typing import Any

from showme.clients.bench.resume import dialogd_resume_ms
from showme.clients.bench.store_figures import LearnerFold, run_store_bench
from showme.clients.simulated.sessions import local_engine
from showme.clients.simulated.teacher import SimulatedTeacher
from showme.schema.events import Event, SessionStarted
from showme.schema.game import CONNECT4
from showme.schema.wire import AnswerQuestion, StartSession
from showme.service.knowledge.learner import LearnerState, evolve
from showme.service.knowledge.snapshot import SNAPSHOT_VERSION, state_from_json, state_to_json
from showme.service.sessions.local import open_locally
from showme.service.sessions.ports import CountingSessionIds

LEARNER: LearnerFold[LearnerState] = LearnerFold(
    "learning core", LearnerState(), evolve, state_to_json, state_from_json, SNAPSHOT_VERSION
)
PARAMS = {"p_u": 5e-5, "max_turns": 10**7, "noise": 0.1}


def start(session_id: str) -> Event:
    return SessionStarted(
        session_id=session_id,
        learner=session_id,  # a learner is its stream: the long logs are named so
        game="connect4",
        policy="semi-random",
        seed=7,
        params=PARAMS,
        teacher="sim",
    )


def start_command(learner: str) -> StartSession:
    """The command that starts what `start(learner)` records."""
    first = start(learner)
    assert isinstance(first, SessionStarted)
    return StartSession(
        learner=first.learner,
        game=first.game,
        policy=first.policy,
        seed=first.seed,
        params=first.params,
    )


class RealExchanges:
    """Hands out the batches of one long real session, restarting it at turn 1: the
    session engine runs it on a memory store, and each commit is one batch."""

    def __init__(self) -> None:
        self._batches: Iterator[list[Event]] = iter(())

    def _session(self, session_id: str) -> Iterator[list[Event]]:
        engine = local_engine(ids=CountingSessionIds(prefix=session_id))
        opening = start_command(session_id).model_copy(update={"session_id": session_id})
        open_locally(engine, opening)
        teacher = SimulatedTeacher(CONNECT4, seed=7, noise=PARAMS["noise"])
        learner = opening.learner
        seen = engine.store.stream_version(learner)
        while True:
            ask = engine.live[session_id].ask
            assert ask is not None
            answer = AnswerQuestion(
                correlation_id=ask.correlation_id, session_id=session_id, answer=teacher.answer(ask)
            )
            engine.handle(answer)
            batch = [r.event for r in engine.store.read(learner, after=seen)]
            seen += len(batch)
            yield batch

    def __call__(self, session_id: str, turn: int, rng: random.Random) -> list[Event]:
        if turn == 1:
            self._batches = self._session(session_id)
        return next(self._batches)


def run(
    lengths: tuple[int, ...] = (1000, 10000, 100000), append_exchanges: int = 2000
) -> dict[str, Any]:
    command = start_command("bench")
    return run_store_bench(
        learner=LEARNER,
        make_exchange=RealExchanges(),
        make_start=start,
        lengths=lengths,
        append_exchanges=append_exchanges,
        on_logs=lambda url, streams: dialogd_resume_ms(url, streams, command),
    )

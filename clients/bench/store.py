"""`showme bench store`: the store's bench with the real learner plugged in.

Exchanges are real turn exchanges of the learning core with their belief updates: a
Connect Four learner taught by a noisy simulated teacher, with P_u so small that no belief
ever settles, so the dialog goes on for as long as the log needs to be (a robot taught for
a long time by someone it does not trust). The fold is the real `evolve`; snapshots are
`state_to_json`.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Iterator
from typing import Any

from showme.clients.bench.resume import dialogd_resume_ms
from showme.clients.bench.store_figures import run_store_bench
from showme.clients.bench.store_logs import LearnerFold
from showme.clients.evaluation.sessions import local_engine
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
    """Hands out the batches of one long real session, from turn 1 for each session id:
    the session engine runs it once on a memory store, each commit one batch, and every
    later session gets the same batches under its own id (the dialog does not depend on
    the session's name, and deciding it is the bench's slowest part)."""

    def __init__(self) -> None:
        self._batches: list[list[Event]] = []
        self._session = self._teach(GENERATOR)

    @staticmethod
    def _teach(session_id: str) -> Iterator[list[Event]]:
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
        while len(self._batches) < turn:
            self._batches.append(next(self._session))
        rename = {"session_id": session_id}
        return [event.model_copy(update=rename) for event in self._batches[turn - 1]]


GENERATOR = "bench-exchanges"
"""The session id the batches are decided under."""


def run(
    lengths: tuple[int, ...] = (1000, 10000),
    append_exchanges: int = 1000,
    step: Callable[[str], None] = lambda _: None,
) -> dict[str, Any]:
    command = start_command("bench")
    return run_store_bench(
        learner=LEARNER,
        make_exchange=RealExchanges(),
        make_start=start,
        lengths=lengths,
        append_exchanges=append_exchanges,
        on_logs=lambda url, streams: dialogd_resume_ms(url, streams, command),
        step=step,
    )

"""Sessions with the simulated teacher in this process: demo, eval, regression logs, benches.

They run the one session engine (`showme.service.sessions`) exactly as dialogd does, with
memory adapters in place of Zenoh: a memory publisher, no robot (the teacher's
demonstrations are taken as shown), and an in-memory store unless a real one is given.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence

from showme.clients.simulated.result import SessionResult
from showme.clients.simulated.teacher import simulated_teacher
from showme.schema.game import game_spec
from showme.schema.ports import Teacher
from showme.schema.wire import ResumeSession, SessionParams, StartSession
from showme.service.sessions.engine import SessionEngine
from showme.service.sessions.learners import load_learner
from showme.service.sessions.local import open_locally, teach_locally
from showme.service.sessions.ports import CountingSessionIds, MemoryPublisher, SessionIds
from showme.service.store import EventStore
from showme.service.store.memory import InMemoryEventStore

#: The two demonstrations of section 4.3: four in the bottom row from the second column,
#: and four up the last column.
PAPER_DEMONSTRATIONS = ((1, 2, 3, 4), (6, 13, 20, 27))


def local_engine(
    store: EventStore | None = None, ids: SessionIds | None = None, holder: str = ""
) -> SessionEngine:
    """The engine with memory adapters: nothing leaves this process."""
    return SessionEngine(
        store if store is not None else InMemoryEventStore(),
        robot=None,
        publisher=MemoryPublisher(keep=False),
        clock=time.perf_counter,
        ids=ids or CountingSessionIds(),
        holder=holder,
    )


def run_session(
    game: str,
    policy: str,
    seed: int,
    *,
    teacher: Teacher | None = None,
    teacher_kind: str = "sim",
    noise: float = 0.0,
    max_turns: int | None = None,
    p_u: float = 1.0,
    script: Sequence[Sequence[int]] = (),
    learner: str = "learner",
    store: EventStore | None = None,
    ids: SessionIds | None = None,
    holder: str = "",
    between_turns: Callable[[], None] | None = None,
) -> SessionResult:
    """Teach `learner` one session (going on with its unfinished one, if the store has it).
    `holder` is this process's lease on the learner, when it holds one."""
    engine = local_engine(store, ids, holder)
    before = load_learner(engine.store, learner)
    if teacher is None:
        spec = game_spec(game)
        teacher = simulated_teacher(teacher_kind, spec, seed + before.sessions, noise, script)
    params = SessionParams(p_u=p_u, max_turns=max_turns, noise=noise).as_params()
    interrupted = before.status in ("running", "paused") and before.game == game
    opening = (
        ResumeSession(learner=learner)
        if interrupted
        else StartSession(
            learner=learner,
            game=game,
            policy=policy,
            seed=seed,
            params=params,
            teacher=teacher.kind,
        )
    )
    info = open_locally(engine, opening)
    teach_locally(engine, info.session_id, teacher, between_turns)
    state = load_learner(engine.store, learner)
    events = [r.event for r in engine.store.session_events(info.session_id)]
    return SessionResult(state=state, events=events)

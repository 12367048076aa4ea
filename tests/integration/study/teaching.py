"""A study's session as `showme study serve` will start it: the one session engine, a real
SQLite store, the simulated teacher, and the study's tags in the session's params."""

from __future__ import annotations

from typing import Any

from showme.clients.evaluation.sessions import local_engine
from showme.clients.simulated.teacher import simulated_teacher
from showme.clients.study.assignment import Plan
from showme.clients.study.starts import start_request
from showme.clients.study.study_file import StudyFile
from showme.schema.game import game_spec
from showme.schema.wire import SessionParams, StartSession
from showme.service.sessions.local import open_locally, teach_locally
from showme.service.sessions.ports import RandomSessionIds
from showme.service.store import open_store


def teach(db: str, start: StartSession, noise: float = 0.0) -> str:
    """Teach the session `start` opens to its end with the simulated teacher; its id."""
    store = open_store(db)
    engine = local_engine(store, RandomSessionIds())
    info = open_locally(engine, start)
    teacher = simulated_teacher("sim", game_spec(start.game), start.seed, noise)
    teach_locally(engine, info.session_id, teacher)
    store.close()
    return info.session_id


def teach_planned(db: str, study: StudyFile, plan: Plan, index: int) -> str:
    """The participant's `index`-th game of their plan, as serve will start it."""
    return teach(db, start_request(study, plan, index, teacher="sim"))


def teach_tagged(
    db: str,
    learner: str,
    participant: str,
    condition: str,
    *,
    study: str = "pilot",
    game: str = "connect4",
    policy: str = "best",
    seed: int = 7,
    **params: Any,
) -> None:
    """A session with any params and the study's tags written in by hand."""
    tags = {"study": study, "participant": participant, "condition": condition}
    start = StartSession(
        learner=learner,
        game=game,
        policy=policy,
        seed=seed,
        params=SessionParams(**params, **tags).as_params(),
        session_id=f"{learner}-1",
    )
    teach(db, start, params.get("noise", 0.0))

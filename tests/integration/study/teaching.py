"""A study's session as `showme study serve` will start it: the one session engine, a real
SQLite store, the simulated teacher, and the study's tags in the session's params."""

from __future__ import annotations

from typing import Any

from showme.clients.simulated.sessions import local_engine
from showme.clients.simulated.teacher import simulated_teacher
from showme.schema.game import game_spec
from showme.schema.wire import SessionParams, StartSession
from showme.service.sessions.local import open_locally, teach_locally
from showme.service.store import open_store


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
    store = open_store(db)
    engine = local_engine(store)
    tags = {"study": study, "participant": participant, "condition": condition}
    start = StartSession(
        learner=learner,
        game=game,
        policy=policy,
        seed=seed,
        params=SessionParams(**params, **tags).as_params(),
        session_id=f"{learner}-1",
    )
    info = open_locally(engine, start)
    teacher = simulated_teacher("sim", game_spec(game), seed, params.get("noise", 0.0))
    teach_locally(engine, info.session_id, teacher)
    store.close()

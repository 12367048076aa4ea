"""`showme teach --learner NAME`: a session whose learner lives in the event store."""

from __future__ import annotations

import time
import uuid
from typing import Any

from showme.clients.presentation.session_report import SessionResult
from showme.clients.simulated.teacher import SimulatedTeacher
from showme.schema.game import game_spec
from showme.service.dialog.policies import policy_named
from showme.service.store import open_store, resolve_db_url
from showme.service.teaching import begin, load_learner, teach


def new_session_id() -> str:
    return f"s-{uuid.uuid4().hex[:12]}"


def teach_learner(
    name: str,
    game: str,
    policy: str,
    seed: int,
    *,
    db: str | None = None,
    noise: float = 0.0,
    max_turns: int | None = None,
    p_u: float = 1.0,
    pace: float = 0.0,
) -> SessionResult:
    """Resume the learner (and its interrupted session, if any) and teach it on."""
    spec = game_spec(game)
    policy_named(policy)
    store = open_store(resolve_db_url(db))
    try:
        learner = load_learner(store, name, game)
        params: dict[str, Any] = {"p_u": p_u, "noise": noise}
        if max_turns is not None:
            params["max_turns"] = max_turns
        session = begin(
            store,
            learner,
            name=name,
            game=game,
            policy=policy,
            seed=seed,
            params=params,
            teacher="sim",
            session_id=new_session_id(),
        )
        teacher = SimulatedTeacher(spec, seed=seed + learner.state.sessions, noise=noise)
        pause = (lambda: time.sleep(pace)) if pace > 0 else None
        for _ in teach(store, learner, teacher, clock=time.perf_counter, between_turns=pause):
            pass
        events = [r.event for r in store.session_events(session)]
        return SessionResult(state=learner.state, events=events)
    finally:
        store.close()

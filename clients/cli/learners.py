"""`showme teach --in-process --learner NAME`: a session whose learner lives in the store.

The same engine as dialogd runs it, in this process, on the store at `--db`.
"""

from __future__ import annotations

import time

from showme.clients.presentation.session_report import SessionResult
from showme.clients.simulated.sessions import run_session
from showme.service.sessions.ports import RandomSessionIds
from showme.service.store import open_store, resolve_db_url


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
    store = open_store(resolve_db_url(db))
    try:
        return run_session(
            game,
            policy,
            seed,
            noise=noise,
            max_turns=max_turns,
            p_u=p_u,
            learner=name,
            store=store,
            ids=RandomSessionIds(),
            between_turns=(lambda: time.sleep(pace)) if pace > 0 else None,
        )
    finally:
        store.close()

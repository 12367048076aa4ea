"""`showme teach --in-process --learner NAME`: a session whose learner lives in the store.

The same engine as dialogd runs it, in this process, on the store at `--db`, holding the
learner's lease: refused in one line while a dialogd serves that store or another process
teaches the learner.
"""

from __future__ import annotations

import time
from collections.abc import Sequence

from showme.clients.simulated.result import SessionResult
from showme.clients.simulated.sessions import run_session
from showme.service.sessions.ports import RandomSessionIds
from showme.service.sessions.writers import LearnerLease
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
    teacher: str = "sim",
    script: Sequence[Sequence[int]] = (),
) -> SessionResult:
    """Resume the learner (and its interrupted session, if any) and teach it on."""
    store = open_store(resolve_db_url(db))
    try:
        with LearnerLease(store, name) as lease:

            def between_turns() -> None:
                if pace > 0:
                    time.sleep(pace)
                lease.renew()

            return run_session(
                game,
                policy,
                seed,
                teacher_kind=teacher,
                noise=noise,
                max_turns=max_turns,
                p_u=p_u,
                learner=name,
                store=store,
                ids=RandomSessionIds(),
                holder=lease.holder,
                between_turns=between_turns,
                script=script,
            )
    finally:
        store.close()

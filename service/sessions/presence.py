"""The robot and the teachers coming and going: a session whose robot or teacher is
away pauses, and goes on when it is back. What a pause waits for is in its event
(`SessionPaused.cause`), so a restarted engine knows it too.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from typing import TYPE_CHECKING

from showme.schema.keys import DEFAULT_IDENTITY

if TYPE_CHECKING:
    from showme.service.sessions.engine import SessionEngine

log = logging.getLogger("dialogd")
Owns = Callable[[str], bool]
"""Whether a learner's sessions are the caller's to act on (dialogd's lanes split them)."""


def every_learner(learner: str) -> bool:
    """`Owns` for one engine that acts on every session (in process, and dialogd at boot)."""
    return True


def robot_changed(engine: SessionEngine, alive: bool, owns: Owns = every_learner) -> None:
    engine.robot_alive = alive and engine.robot is not None
    view = engine.view()
    for live in engine.lives():
        if not owns(live.state.learner) or not view.on_board(live.state.game):
            continue
        if not alive and live.status == "running":
            log.warning("%s: robotd went away; pausing", live.session_id)
            engine.pause_live(live, "robot")
        elif alive and live.status == "paused" and live.state.paused_by == "robot":
            log.info("%s: robotd is back; going on", live.session_id)
            engine.resume_live(live, "robotd is back")
    engine.flush()


def teacher_seen(
    engine: SessionEngine,
    session_id: str,
    token: str,
    present: bool,
    identity: str = DEFAULT_IDENTITY,
) -> None:
    """A teacher's client for `session_id` appeared or vanished (its liveliness token).
    Only the owner's own teachers count: another identity's token naming the session
    neither keeps it going nor brings it back."""
    live = engine.live.get(session_id)
    if live is None or live.owner != identity:
        return
    tokens = engine.teachers.setdefault(session_id, set())
    if present:
        tokens.add(token)
        engine.teacher_gone_at.pop(session_id, None)
        live = engine.live.get(session_id)
        if live and live.status == "paused" and live.state.paused_by == "teacher_gone":
            engine.resume_live(live, "the teacher is back")
    else:
        tokens.discard(token)
        if not tokens:
            engine.teacher_gone_at[session_id] = engine.clock()
    engine.flush()


def tick(engine: SessionEngine, owns: Owns = every_learner) -> None:
    """Pause the sessions whose teachers have been gone longer than the grace period."""
    now = engine.clock()
    for session_id, since in list(engine.teacher_gone_at.items()):
        live = engine.live.get(session_id)
        if now - since < engine.teacher_grace_s or (live and not owns(live.state.learner)):
            continue
        engine.teacher_gone_at.pop(session_id, None)
        if live is not None and live.status == "running":
            log.info("%s: its teacher is gone; pausing", session_id)
            engine.pause_live(live, "teacher_gone")
    engine.flush()

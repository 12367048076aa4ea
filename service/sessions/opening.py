"""Opening and pausing sessions: start one (superseding the learner's unfinished one,
unless another participant of a study teaches it), resume one, pause one. Each command is
checked in full before anything is written (`checks.py`), then committed through the
engine (`SessionEngine.commit`), which asks the session's first question
(`SessionEngine.prepare`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from pydantic import BaseModel

from showme.schema.events import Event, SessionFinished, SessionStarted
from showme.schema.wire import (
    ErrorReply,
    PauseSession,
    ResumeSession,
    SessionStatus,
    StartSession,
)
from showme.service.knowledge.learner import LearnerState
from showme.service.sessions.checks import name_refusal, start_refusal
from showme.service.sessions.learners import load_learner
from showme.service.sessions.live import NO_ROBOT, Live

if TYPE_CHECKING:
    from showme.service.sessions.engine import SessionEngine


def start(engine: SessionEngine, m: StartSession, caller: str) -> BaseModel:
    refusal = start_refusal(m, engine.games)
    if refusal is not None:
        return refusal
    m = m.model_copy(update={"game": engine.games.resolve(m.game)})
    owner = engine.owner_of(m.learner)
    if owner and owner != caller:
        return ErrorReply(code="forbidden", message=f"learner {m.learner!r} is not {caller}'s")
    session_id = m.session_id or engine.ids.new()
    if session_id in engine.live or engine.store.session(session_id) is not None:
        return ErrorReply(code="session_exists", message=f"session {session_id} exists")
    elsewhere = engine.held_elsewhere(m.learner)
    if elsewhere:
        who = elsewhere.rsplit(":", 1)[0]
        message = f"learner {m.learner!r} is being taught by {who}: wait, or pick another"
        return ErrorReply(code="conflict", message=message)
    current = next((v for v in engine.lives() if v.state.learner == m.learner), None)
    state = current.state if current else load_learner(engine.store, m.learner)
    if state.game and state.game != m.game:
        message = f"learner {m.learner!r} learns {state.game}, not {m.game}: pick another name"
        return ErrorReply(code="learner_mismatch", message=message)
    if refusal := _other_participant(m, state):
        return refusal
    return _start(engine, m, caller, session_id, state, current)


def _other_participant(m: StartSession, state: LearnerState) -> ErrorReply | None:
    """A study's participants all reach dialogd through one web server, so one identity:
    a learner taught by one participant is never started (and its session never
    superseded) by another, or by a start that names no participant."""
    if not state.session_id:
        return None
    held = state.params.get("participant")
    asked = m.params.get("participant")
    if held == asked:
        return None
    whose = f"participant {held}" if held else "a teacher outside the study"
    message = f"learner {m.learner!r} is taught by {whose}: pick another name"
    return ErrorReply(code="conflict", message=message)


def _start(
    engine: SessionEngine,
    m: StartSession,
    caller: str,
    session_id: str,
    state: LearnerState,
    old: Live | None,
) -> BaseModel:
    events: list[Event] = []
    if state.status in ("running", "paused"):  # a learner is taught in one session at a time
        reason = f"superseded by session {session_id}"
        events.append(SessionFinished(session_id=state.session_id or "", reason=reason))
        if old is not None:
            engine.forget(old.session_id)
    events.append(
        SessionStarted(
            session_id=session_id,
            learner=m.learner,
            game=m.game,
            policy=m.policy,
            seed=m.seed,
            params=dict(m.params),
            teacher=m.teacher,
            resumed_from=state.session_id,
            owner=caller,
        )
    )
    live = engine.live[session_id] = Live(state)
    engine.commit(live, events)
    for ended in events[:-1]:  # tell whoever waits on the superseded session
        reason = getattr(ended, "reason", "")
        engine.publisher.status(
            live.owner,
            SessionStatus(session_id=ended.session_id, status="finished", reason=reason),
        )
    engine.prepare(live)
    return live.info()


def current(engine: SessionEngine, learner: str) -> Live | None:
    """The learner's unfinished session, live or taken up from the store."""
    live = next((v for v in engine.lives() if v.state.learner == learner), None)
    if live is not None:
        return live
    state = load_learner(engine.store, learner)
    if state.session_id and state.status in ("running", "paused"):
        return engine.take(learner, state.session_id)
    return None


def resume(engine: SessionEngine, m: ResumeSession, caller: str) -> BaseModel:
    refusal = name_refusal("session", m.session_id) if m.session_id else None
    if refusal is None and m.learner is not None:
        refusal = name_refusal("learner", m.learner)
    if refusal is not None:
        return refusal
    live = engine.get(m.session_id) if m.session_id else engine.current(m.learner or "")
    if live is None:
        return ErrorReply(code="unknown_session", message="no such unfinished session")
    if refused := engine.forbidden(live, caller):
        return refused
    if live.status == "paused":
        if live.state.paused_by == "robot" and not engine.robot_alive:
            return ErrorReply(code="robot_unavailable", message=NO_ROBOT)
        engine.resume_live(live, "the teacher resumed")
    return live.info()


def pause(engine: SessionEngine, m: PauseSession, caller: str) -> BaseModel:
    live = engine.get(m.session_id)
    if live is None:
        return engine.stored_info(m.session_id, caller)  # finished: nothing to pause
    if refused := engine.forbidden(live, caller):
        return refused
    if live.status == "running":
        engine.pause_live(live, "teacher", m.reason[:200])
    return live.info()

"""A session driven in this process: the engine and a teacher, with no bus between.

This is what a teacher link does over Zenoh, minus the network: take the pending
question, let the teacher answer it, hand the answer to the engine. `showme teach
--in-process`, `eval`, the regression recorder and the benches all run sessions this way,
so they exercise the very turn path dialogd runs.
"""

from __future__ import annotations

from collections.abc import Callable

from pydantic import BaseModel

from showme.schema.ports import Teacher
from showme.schema.wire import (
    AnswerQuestion,
    ErrorReply,
    GetPending,
    PauseSession,
    PendingQuestion,
    ResumeSession,
    SessionInfo,
    StartSession,
)
from showme.service.sessions.engine import SessionEngine


class SessionRefused(RuntimeError):
    """The engine said no: the reply's code and its one-line reason."""

    def __init__(self, reply: ErrorReply) -> None:
        super().__init__(reply.message)
        self.code = reply.code


def _expect(reply: BaseModel) -> BaseModel:
    if isinstance(reply, ErrorReply):
        raise SessionRefused(reply)
    return reply


def open_locally(engine: SessionEngine, opening: StartSession | ResumeSession) -> SessionInfo:
    info = _expect(engine.handle(opening))
    assert isinstance(info, SessionInfo)
    return info


def teach_locally(
    engine: SessionEngine,
    session_id: str,
    teacher: Teacher,
    between_turns: Callable[[], None] | None = None,
) -> SessionInfo:
    """Answer the session's questions until it finishes or pauses; its info at the end."""
    while True:
        pending = _expect(engine.handle(GetPending(session_id=session_id)))
        assert isinstance(pending, PendingQuestion)
        ask = pending.question
        if ask is None:
            return pending.session
        act = teacher.answer(ask)
        if act is None:
            paused = _expect(engine.handle(PauseSession(session_id=session_id)))
            assert isinstance(paused, SessionInfo)
            return paused
        answer = AnswerQuestion(
            correlation_id=ask.correlation_id, session_id=session_id, answer=act
        )
        _expect(engine.handle(answer))
        if between_turns:
            between_turns()

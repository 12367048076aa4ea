"""The turn itself: a teacher's answer to the question asked, and the question pending.

`answer` is the one path of a turn (see `engine.py`): match the answer to the question,
read the demonstration with the robot when it is to be read, let the pure manager decide,
commit, and go on to the next question.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from pydantic import BaseModel

from showme.schema.acts import Inform
from showme.schema.board import Board
from showme.schema.ports import RobotUnavailable
from showme.schema.wire import (
    AnswerAccepted,
    AnswerQuestion,
    AskQuestion,
    ErrorReply,
    GetPending,
    PendingQuestion,
    SessionInfo,
)
from showme.service.dialog.manager import AnswerError, WrongActError, decide_answer
from showme.service.sessions import board
from showme.service.sessions.live import Live
from showme.service.sessions.questions import image_digest, turn_of

if TYPE_CHECKING:
    from showme.service.sessions.engine import SessionEngine


def pending(engine: SessionEngine, m: GetPending, caller: str) -> BaseModel:
    live = engine.get(m.session_id)
    if live is None:
        info = engine.stored_info(m.session_id, caller)
        return PendingQuestion(session=info) if isinstance(info, SessionInfo) else info
    if refused := engine.forbidden(live, caller):
        return refused
    question = live.ask if live.status == "running" else None
    return PendingQuestion(session=live.info(), question=question)


def answer(engine: SessionEngine, m: AnswerQuestion, caller: str) -> BaseModel:
    live = engine.get(m.session_id)
    if live is None:
        return _answer_to_gone(engine, m)
    if refused := engine.forbidden(live, caller):
        return refused
    ask = live.ask
    if ask is None or m.correlation_id != ask.correlation_id:
        return _stale(m, live)
    if _robot_reads(ask, m) and (refused := board.lent_elsewhere(engine, ask.correlation_id)):
        return refused
    began = engine.clock()
    try:
        observed = _observe(engine, ask, m)
        observed_at = engine.clock()
        events = decide_answer(
            live.state,
            ask.question,
            m.answer,
            observed=observed,
            timings={
                "decide_ms": live.decide_ms,
                "answer_ms": (engine.clock() - live.asked_at) * 1e3,
            },
            images=(image_digest(ask.image_png_b64),) if ask.image_png_b64 else (),
        )
    except RobotUnavailable as error:
        engine.pause_live(live, "robot")
        return ErrorReply(code="robot_unavailable", message=str(error))
    except WrongActError as error:
        return ErrorReply(code="wrong_act", message=str(error))
    except AnswerError as error:
        return ErrorReply(code="bad_answer", message=str(error))
    live.ask = None
    decided = engine.clock()
    engine.commit(live, events)
    committed = engine.clock()
    if live.status == "finished":
        engine.finish_live(live, events)
    else:
        engine.prepare(live)
    if engine.turn_steps is not None:
        drawn = live.ask is not None and live.ask.image_png_b64 is not None
        engine.record_turn(
            {
                "observe_ms": (observed_at - began) * 1e3,
                "decide_ms": (decided - observed_at) * 1e3,
                "commit_ms": (committed - decided) * 1e3,
                "next_question_ms": (engine.clock() - committed) * 1e3,
                "robot": float(observed is not None or drawn),
            }
        )
    return AnswerAccepted(correlation_id=m.correlation_id, status=live.status)


def _observe(engine: SessionEngine, ask: AskQuestion, m: AnswerQuestion) -> Board | None:
    """The demonstration as the camera sees it, when the robot is to read it."""
    if not _robot_reads(ask, m):
        return None
    if engine.robot is None:
        raise RobotUnavailable("no robot to read the demonstration")
    return engine.robot.observe()


def _robot_reads(ask: AskQuestion, m: AnswerQuestion) -> bool:
    """Whether the answer is a demonstration the robot's camera is to read."""
    return bool(ask.robot_observes and isinstance(m.answer, Inform) and m.answer.demonstration)


def _stale(m: AnswerQuestion, live: Live) -> BaseModel:
    turn = turn_of(m.correlation_id, m.session_id)
    if turn is not None and turn < live.state.turn:
        return AnswerAccepted(correlation_id=m.correlation_id, duplicate=True, status=live.status)
    if live.status != "running":
        code = "paused" if live.status == "paused" else "finished"
        return ErrorReply(code=code, message=f"session {m.session_id} is {live.status}")
    shown = m.correlation_id[:80]
    return ErrorReply(code="unknown_correlation", message=f"{shown} is not the question asked")


def _answer_to_gone(engine: SessionEngine, m: AnswerQuestion) -> BaseModel:
    """An answer repeated after its session finished is acknowledged, not an error."""
    row = engine.store.session(m.session_id)
    if row is None:
        return engine.unknown(m.session_id)
    if turn_of(m.correlation_id, m.session_id) is not None:
        return AnswerAccepted(correlation_id=m.correlation_id, duplicate=True, status="finished")
    return ErrorReply(code="finished", message=f"session {m.session_id} is finished")

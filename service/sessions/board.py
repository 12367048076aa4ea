"""The robot's board, lent to one teacher's demonstration at a time.

There is one board and robotd takes orders from whoever sends them, so a second teacher's
first disc cleared the first teacher's demonstration before the robot read it. Teachers
place their discs through the engine instead (`Place` to `showme/dialogd/<you>/place`);
the engine lends the board to the set-up of one question that waits for a demonstration
on it, refuses other teachers' discs as `busy` while that question waits (up to
`HOLD_S` after its last disc), and clears the board when a new set-up takes it. An answer
is read from the board only when the board holds no other question's discs
(`lent_elsewhere`): a teacher who answers without placing would otherwise be read the
discs another teacher set up.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from pydantic import BaseModel

from showme.schema.ports import RobotUnavailable
from showme.schema.wire import ErrorReply, Place, Placed
from showme.service.sessions.checks import name_refusal

if TYPE_CHECKING:
    from showme.service.sessions.engine import SessionEngine

HOLD_S = 120.0
"""How long a set-up keeps the board after its last disc while its question waits."""


@dataclass
class BoardLoan:
    """Who has the board: a set-up (`<correlation id>#<token>`), its session and question."""

    setup: str = ""
    session_id: str = ""
    question: str = ""
    last_at: float = 0.0


def place(engine: SessionEngine, m: Place, caller: str) -> BaseModel:
    """Drop one of the teacher's discs on the robot's board, for the question it names."""
    if m.by != "hand":
        return ErrorReply(code="forbidden", message="only dialogd moves the robot's arm")
    question, _, _ = (m.board_for or "").partition("#")
    session_id = question.rpartition(".")[0]
    refusal = name_refusal("set-up (Place.board_for = <correlation id>#<token>)", question)
    if refusal is not None:
        return refusal
    live = engine.get(session_id)
    if live is None:
        return engine.unknown(session_id)
    refusal = engine.forbidden(live, caller)
    if refusal is not None:
        return refusal
    ask = live.ask
    if ask is None or ask.correlation_id != question or not ask.robot_observes:
        message = (
            f"session {session_id} does not wait for a demonstration on the board at {question}"
        )
        return ErrorReply(code="out_of_turn", message=message)
    if engine.robot is None or not engine.robot_alive:
        return ErrorReply(code="robot_unavailable", message="no robot to place the disc on")
    with engine.board_lock:  # two learners' teachers may place at once (dialogd's lanes)
        loan = engine.board
        try:
            if loan.setup != m.board_for:
                if _held_by_another(engine, loan, question):
                    message = "the robot's board holds another teacher's demonstration: try again"
                    return ErrorReply(code="busy", message=message + " once the robot has read it")
                engine.robot.reset()
                engine.board = loan = BoardLoan(m.board_for or "", session_id, question)
            row = engine.robot.place(m.column, m.piece, "hand")
        except RobotUnavailable as error:
            return ErrorReply(code="robot_unavailable", message=str(error))
        loan.last_at = engine.clock()
    return Placed(column=m.column, piece=m.piece, row=row)


def _held_by_another(engine: SessionEngine, loan: BoardLoan, question: str) -> bool:
    """Whether the board is lent to another question that still waits for it."""
    if not loan.setup or loan.question == question:
        return False  # nobody has it, or it is this question's (a second try)
    holder = engine.live.get(loan.session_id)
    ask = holder.ask if holder is not None else None
    waiting = ask is not None and ask.correlation_id == loan.question
    return waiting and engine.clock() - loan.last_at < HOLD_S


def lent_elsewhere(engine: SessionEngine, question: str) -> ErrorReply | None:
    """The refusal of an answer to `question` while the board holds discs set up for
    another question (`busy` while that one still waits to be read); None when the board is
    this question's, or lent to nobody (a teacher in process sets it up by hand)."""
    with engine.board_lock:
        loan = engine.board
        if not loan.setup or loan.question == question:
            return None
        if _held_by_another(engine, loan, question):
            message = "the robot's board holds another teacher's demonstration: answer again"
            return ErrorReply(code="busy", message=message + " once the robot has read it")
    message = (
        "the robot's board holds the discs of another question: place this demonstration's "
        "discs (Place with board_for) and answer again"
    )
    return ErrorReply(code="bad_answer", message=message)

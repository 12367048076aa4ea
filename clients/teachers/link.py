"""A teacher attached to dialogd over Zenoh: one loop for every kind of teacher.

A `Teacher` (`showme.schema.ports`) sees each `AskQuestion` and returns a teacher act
(None: pause and leave). The link does the rest: attach or start a session, set a
demonstration up on the robot's board when dialogd will read it with the camera, send the
answer under the question's correlation id, and tell the teacher when dialogd or the robot
goes away and comes back. Nothing here times out on the teacher.
"""

from __future__ import annotations

import logging
import queue
import time
import uuid
from dataclasses import dataclass, field
from typing import Any

from showme.bus import Bus, BusError
from showme.schema.acts import Inform, TeacherAct
from showme.schema.board import Board
from showme.schema.events import Event
from showme.schema.ports import Teacher
from showme.schema.wire import (
    AnswerAccepted,
    AnswerQuestion,
    AskQuestion,
    ErrorReply,
    GetPending,
    Message,
    PauseSession,
    PendingQuestion,
    Place,
    Placed,
    ReadStream,
    ResumeSession,
    SessionInfo,
    SessionStatus,
    StartSession,
    StreamEvents,
)

log = logging.getLogger("teacher")
COMMAND_TIMEOUT_S = 30.0


@dataclass
class Outcome:
    session_id: str
    learner: str
    status: str
    round_trips: list[tuple[float, bool, bool]] = field(default_factory=list)
    """(ms from answer sent to next question received, whether that question has an image,
    whether the robot worked on the turn: read a demonstration or drew a picture)."""


def identity_refused(bus: Bus, error: BusError) -> bool:
    """Whether a request nothing heard was refused for this identity: dialogd is up, so the
    router's access control dropped it (under the TLS router, a process may use only the
    keys of its certificate's common name). The router drops such a request at once, so
    this is known at once, not after the command's timeout."""
    return error.dropped and bus.is_alive(bus.keys.alive("dialogd"), timeout=2.0)


def identity_hint(bus: Bus) -> str:
    """The one line that follows a request `identity_refused`."""
    return (
        f" (dialogd is up: under the TLS router, --identity {bus.keys.identity} "
        "must be the common name of your certificate)"
    )


def open_session(
    bus: Bus, start: StartSession | None, session_id: str | None, learner: str | None
) -> SessionInfo:
    """Start a session, or resume/reattach to one already there."""
    if start is not None:
        return bus.expect(bus.keys.dialogd("start"), start, SessionInfo, COMMAND_TIMEOUT_S)
    return bus.expect(
        bus.keys.dialogd("resume"),
        ResumeSession(session_id=session_id, learner=learner),
        SessionInfo,
        COMMAND_TIMEOUT_S,
    )


def place_demonstration(bus: Bus, board: Board, question: str) -> None:
    """The teacher's hand drops the demonstration's discs, bottom row first. Each set-up
    is named (the question's correlation id and a fresh token), and robotd clears the board
    before the first disc of a name it has not seen: a second try at the same question
    starts from an empty board too."""
    setup = f"{question}#{uuid.uuid4().hex[:8]}"
    for cell in range(board.rows * board.cols):
        piece = board.top(cell)
        if piece:
            bus.expect(
                bus.keys.dialogd("place"),  # dialogd lends the board to one set-up at a time
                Place(column=cell % board.cols, piece=piece, by="hand", board_for=setup),
                Placed,
            )


class TeacherLink:
    def __init__(self, bus: Bus, teacher: Teacher, info: SessionInfo) -> None:
        self.bus, self.teacher, self.info = bus, teacher, info
        self.inbox: queue.Queue[tuple[float, str, Any]] = queue.Queue()
        self.answered: set[str] = set()
        self.sent_at: float | None = None
        self.robot_reads = False
        self.outcome = Outcome(info.session_id, info.learner, info.status)

    def _put(self, kind: str, item: Any) -> None:
        """Queue for the loop; tell the teacher at once of dialogd or the robot going away
        or coming back, even while they are thinking over a question."""
        if kind == "dialogd":
            self.teacher.notice(
                "dialogd is here" if item else "dialogd went away: waiting for it to come back"
            )
        elif isinstance(item, SessionStatus):
            self.teacher.notice(f"session {item.status}: {item.reason}")
        self.inbox.put((time.perf_counter(), kind, item))

    def attach(self) -> None:
        sid = self.info.session_id
        self.bus.subscribe(self.bus.keys.session_all(sid), lambda _k, m: self._put("msg", m))
        self.bus.declare_alive(self.bus.keys.teacher_alive(sid, self.bus.zid))
        self.bus.watch_alive(
            self.bus.keys.alive("dialogd"), lambda _k, up: self._put("dialogd", up)
        )

    def _fetch_pending(self) -> None:
        try:
            pending = self.bus.expect(
                self.bus.keys.dialogd("pending"),
                GetPending(session_id=self.info.session_id),
                PendingQuestion,
                COMMAND_TIMEOUT_S,
            )
        except BusError as error:
            self.teacher.notice(f"could not fetch the pending question: {error}")
            return
        if pending.question is not None:
            self._put("msg", pending.question)
        elif pending.session.status != "running":
            self._put(
                "msg",
                SessionStatus(
                    session_id=self.info.session_id,
                    status=pending.session.status,
                    reason=pending.session.reason or "",
                ),
            )

    def run(self) -> Outcome:
        """Answer questions until the session finishes or the teacher pauses it."""
        while True:
            at, kind, item = self.inbox.get()
            if kind == "dialogd":
                if item:
                    self._fetch_pending()
                continue
            done = self._message(at, item)
            if done:
                self.outcome.status = done
                return self.outcome

    def _message(self, at: float, message: Message) -> str | None:
        if isinstance(message, SessionStatus):
            return "finished" if message.status == "finished" else None
        if not isinstance(message, AskQuestion) or message.correlation_id in self.answered:
            return None
        if self.sent_at is not None:
            drawn = message.image_png_b64 is not None
            self.outcome.round_trips.append(
                ((at - self.sent_at) * 1e3, drawn, drawn or self.robot_reads)
            )
            self.sent_at = None
        act = self.teacher.answer(message)
        if act is None:
            self.bus.expect(
                self.bus.keys.dialogd("pause"),
                PauseSession(session_id=message.session_id),
                SessionInfo,
            )
            return "paused"
        return self._send(message, act)

    def _send(self, ask: AskQuestion, act: TeacherAct) -> str | None:
        try:
            self.robot_reads = bool(
                ask.robot_observes and isinstance(act, Inform) and act.demonstration
            )
            if self.robot_reads and isinstance(act, Inform) and act.demonstration:
                place_demonstration(self.bus, act.demonstration.board, ask.correlation_id)
            self.sent_at = time.perf_counter()
            reply = self.bus.request(
                self.bus.keys.dialogd("answer"),
                AnswerQuestion(
                    correlation_id=ask.correlation_id, session_id=ask.session_id, answer=act
                ),
                COMMAND_TIMEOUT_S,
            )
        except BusError as error:
            self.sent_at = None
            code = error.reply.code if isinstance(error.reply, ErrorReply) else "gone"
            self.teacher.notice(f"answer not taken ({code}): {error}")
            if code == "bad_answer":
                self._put("msg", ask)  # ask again: the teacher may put it right
            return None
        self.answered.add(ask.correlation_id)
        if isinstance(reply, AnswerAccepted) and reply.status == "finished":
            return "finished"
        return None


def session_events(bus: Bus, learner: str) -> tuple[Event, ...]:
    return bus.expect(
        bus.keys.dialogd("stream"), ReadStream(learner=learner), StreamEvents, COMMAND_TIMEOUT_S
    ).events

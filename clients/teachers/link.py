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
from showme.clients.teachers.dialogd_calls import DialogdCalls, new_session_id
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
NO_SESSION = SessionInfo(session_id="", learner="", game="", policy="", status="running")
"""The info of a link not yet opened."""


@dataclass
class Outcome:
    session_id: str
    learner: str
    status: str
    round_trips: list[tuple[float, bool, bool]] = field(default_factory=list)
    """(ms from answer sent to next question received, whether that question has an image,
    whether the robot worked on the turn: read a demonstration or drew a picture)."""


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
    """One teacher's session over Zenoh. Every command goes through `DialogdCalls`, so a
    dialogd that is slow, stalled or restarted is asked again until it answers or the
    calls' deadline passes (`DialogdGone` out of `open` or `run`, its text the one line
    to show); a question that does not come is asked for again (`GetPending`)."""

    def __init__(
        self,
        bus: Bus,
        teacher: Teacher,
        info: SessionInfo | None = None,
        calls: DialogdCalls | None = None,
    ) -> None:
        self.bus, self.teacher, self.info = bus, teacher, info or NO_SESSION
        self.calls = calls or DialogdCalls(bus, teacher.notice)
        self.inbox: queue.Queue[tuple[float, str, Any]] = queue.Queue()
        self.answered: set[str] = set()
        self.sent_at: float | None = None
        self.robot_reads = False
        self.subscribed: str | None = None
        self.said: tuple[str, str] | None = None
        self.outcome = Outcome(self.info.session_id, self.info.learner, self.info.status)

    def open(
        self, start: StartSession | None, session_id: str | None, learner: str | None
    ) -> SessionInfo:
        """Start a session (under an id picked here) or resume one, then attach. The
        session's keys are subscribed to before the start is sent, so its first question
        cannot be published before anyone listens; a resume by learner learns the id from
        the reply, and the pending question is fetched after attaching in every case."""
        if start is not None and start.session_id is None:
            start = start.model_copy(update={"session_id": new_session_id()})
        known = start.session_id if start is not None else session_id
        if known:
            self._subscribe(known)
        if start is not None:
            self.info = self.calls.start(start)
        else:
            resume = ResumeSession(session_id=session_id, learner=learner)
            self.info = self.calls.expect(resume, SessionInfo)
        self.outcome = Outcome(self.info.session_id, self.info.learner, self.info.status)
        self.attach()
        return self.info

    def _put(self, kind: str, item: Any) -> None:
        """Queue for the loop; tell the teacher at once of dialogd or the robot going away
        or coming back, even while they are thinking over a question."""
        if kind == "dialogd":
            self.calls.presence(bool(item))
        elif isinstance(item, SessionStatus):
            said = (item.status, item.reason)
            if said != self.said:  # the same status fetched again is not news
                self.teacher.notice(f"session {item.status}: {item.reason}")
            self.said = said
        self.inbox.put((time.perf_counter(), kind, item))

    def _subscribe(self, session_id: str) -> None:
        if self.subscribed != session_id:
            self.bus.subscribe(
                self.bus.keys.session_all(session_id), lambda _k, m: self._put("msg", m)
            )
            self.subscribed = session_id

    def attach(self) -> None:
        sid = self.info.session_id
        self._subscribe(sid)
        self.bus.declare_alive(self.bus.keys.teacher_alive(sid, self.bus.zid))
        self.bus.watch_alive(
            self.bus.keys.alive("dialogd"), lambda _k, up: self._put("dialogd", up)
        )

    def _fetch_pending(self) -> None:
        try:
            pending = self.calls.expect(
                GetPending(session_id=self.info.session_id), PendingQuestion
            )
        except BusError as error:  # refused: the session is not there to be taught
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
            try:
                at, kind, item = self.inbox.get(timeout=self.calls.attempt_s)
            except queue.Empty:  # no question for a while: ask for it (one may be lost)
                self._fetch_pending()
                continue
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
            self.calls.expect(PauseSession(session_id=message.session_id), SessionInfo)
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
            reply = self.calls.request(
                AnswerQuestion(
                    correlation_id=ask.correlation_id, session_id=ask.session_id, answer=act
                )
            )
        except BusError as error:  # the robot's hand did not take the demonstration
            self.sent_at = None
            self.teacher.notice(f"answer not taken (robot): {error}")
            return None
        if isinstance(reply, ErrorReply):
            self.sent_at = None
            self.teacher.notice(f"answer not taken ({reply.code}): {reply.message}")
            if reply.code == "bad_answer":
                self._put("msg", ask)  # ask again: the teacher may put it right
            return None
        self.answered.add(ask.correlation_id)
        if isinstance(reply, AnswerAccepted) and reply.status == "finished":
            return "finished"
        return None


def session_events(bus: Bus, learner: str) -> tuple[Event, ...]:
    calls = DialogdCalls(bus, lambda _text: None)
    return calls.expect(ReadStream(learner=learner), StreamEvents).events

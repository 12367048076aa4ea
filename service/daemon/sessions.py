"""dialogd's sessions: the pure core driven by messages, committed through the store port.

Each method takes one wire message and returns the reply; the bus and the clock come in
from the bootstrap, so this module never opens anything itself. A question's correlation
id is `<session>.<turn>`: it follows from the learner's state, so a restarted dialogd
asks the very same question under the same id, and an answer to any earlier turn is
recognised as already applied (a repeated answer changes nothing).
"""

from __future__ import annotations

import base64
import hashlib
import logging
import uuid
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from pydantic import BaseModel

from showme.schema.acts import Finish, Inform, Question, RequestNewWinCondition
from showme.schema.events import (
    DemonstrationObserved,
    Event,
    SessionFinished,
    SessionPaused,
    SessionResumed,
    SessionStarted,
)
from showme.schema.wire import (
    AnswerAccepted,
    AnswerQuestion,
    AskQuestion,
    CommittedEvent,
    ErrorReply,
    GetPending,
    PauseSession,
    PendingQuestion,
    ResumeSession,
    SessionInfo,
    SessionState,
    SessionStatus,
    StartSession,
)
from showme.service.daemon.robot_client import RobotClient, RobotUnavailable
from showme.service.dialog.manager import (
    AnswerError,
    decide_answer,
    decide_next_question,
    finish_reason,
)
from showme.service.dialog.nl import robot_says
from showme.service.dialog.policies import policy_named
from showme.service.dialog.runner import start_events
from showme.service.knowledge.learner import LearnerState, replay
from showme.service.store import EventStore

log = logging.getLogger("dialogd")
ROBOT_GAME = "connect4"
NO_ROBOT = "no robot present: waiting for robotd (or restart dialogd with --no-robot)"


@dataclass
class Live:
    """A session dialogd is driving: the learner's state and the question it waits on."""

    state: LearnerState
    ask: AskQuestion | None = None
    paused_by: str | None = None
    asked_at: float = 0.0
    decide_ms: float = 0.0

    @property
    def status(self) -> SessionState:
        s = self.state.status
        return "running" if s == "running" else "paused" if s == "paused" else "finished"


def correlation_id(session_id: str, turn: int) -> str:
    return f"{session_id}.{turn}"


class Sessions:
    def __init__(
        self,
        store: EventStore,
        robot: RobotClient,
        publish: Callable[[str, BaseModel], None],
        keys_question: Callable[[str], str],
        keys_status: Callable[[str], str],
        keys_events: Callable[[str, str], str],
        clock: Callable[[], float],
        render_local: Callable[[str, Question], bytes],
    ) -> None:
        self.store, self.robot, self.publish, self.clock = store, robot, publish, clock
        self.k_question, self.k_status, self.k_events = keys_question, keys_status, keys_events
        self.render_local = render_local
        self.live: dict[str, Live] = {}
        self.robot_alive = True

    # --- loading and committing ---------------------------------------------------------

    def load_unfinished(self) -> None:
        """After a (re)start: every learner's latest session that is not finished."""
        latest: dict[str, str] = {}
        for row in self.store.sessions():
            latest[row.stream_id] = row.session_id if row.status != "finished" else ""
        for learner, session_id in latest.items():
            if session_id:
                state = replay(r.event for r in self.store.read(learner))
                self.live[session_id] = Live(state, paused_by="teacher")
                if state.status == "running":
                    self.live[session_id].paused_by = None
                    self._prepare(session_id)
                log.info("loaded %s (%s, turn %d)", session_id, state.status, state.turn)

    def _commit(self, session_id: str, events: Sequence[Event]) -> None:
        live = self.live[session_id]
        state = live.state
        first = events[0] if events else None
        learner = first.learner if isinstance(first, SessionStarted) else state.learner
        self.store.append(learner, state.version, list(events))
        for event in events:
            state = replay([event], state)
            self.publish(
                self.k_events(state.learner, session_id),
                CommittedEvent(
                    learner=state.learner,
                    session_id=session_id,
                    stream_version=state.version,
                    event=event,
                ),
            )
        live.state = state

    def info(self, session_id: str) -> SessionInfo:
        live = self.live[session_id]
        s = live.state
        return SessionInfo(
            session_id=session_id,
            learner=s.learner,
            game=s.game,
            policy=s.policy,
            status=live.status,
            turn=s.turn,
            reason=live.paused_by and self._reason(live),
        )

    def _reason(self, live: Live) -> str:
        return NO_ROBOT if live.paused_by == "robot" else "paused by the teacher"

    # --- questions ----------------------------------------------------------------------

    def _needs_robot(self, live: Live) -> bool:
        return live.state.game == ROBOT_GAME and self.robot.source != "symbolic"

    def _prepare(self, session_id: str) -> None:
        """Decide the next question, set the robot up for it, publish it. A robot that is
        not there pauses the session instead."""
        live = self.live[session_id]
        started = self.clock()
        question = decide_next_question(live.state)
        live.decide_ms = (self.clock() - started) * 1e3
        s = live.state
        image, source, observes = None, None, False
        try:
            if self._needs_robot(live) and not self.robot_alive:
                raise RobotUnavailable("robotd is away")
            if isinstance(question.act, RequestNewWinCondition) and self._needs_robot(live):
                self.robot.reset()
                observes = True
            if getattr(question.act, "visual", False) and question.boards:
                if s.game == ROBOT_GAME:
                    image, source = self.robot.render(question.boards[0]), self.robot.source
                else:
                    image, source = self.render_local(s.game, question), "symbolic"
        except RobotUnavailable as error:
            log.warning("%s: %s", session_id, error)
            self._pause(session_id, "robot")
            return
        live.ask = AskQuestion(
            correlation_id=correlation_id(session_id, s.turn),
            session_id=session_id,
            learner=s.learner,
            game=s.game,
            turn=s.turn,
            question=question,
            formal=question.act.formal(),
            nl=robot_says(s.spec, question.act, not s.rules),
            image_png_b64=base64.b64encode(image).decode() if image else None,
            image_source=source,
            robot_observes=observes,
        )
        live.asked_at = self.clock()
        self.publish(self.k_question(session_id), live.ask)

    def _pause(self, session_id: str, by: str) -> None:
        live = self.live[session_id]
        live.ask, live.paused_by = None, by
        reason = self._reason(live)
        if live.state.status == "running":
            self._commit(session_id, [SessionPaused(session_id=session_id, reason=reason)])
        self.publish(
            self.k_status(session_id),
            SessionStatus(session_id=session_id, status="paused", reason=reason),
        )

    def _resume(self, session_id: str, reason: str) -> None:
        live = self.live[session_id]
        live.paused_by = None
        self._commit(session_id, [SessionResumed(session_id=session_id, reason=reason)])
        self.publish(
            self.k_status(session_id),
            SessionStatus(session_id=session_id, status="running", reason=reason),
        )
        self._prepare(session_id)

    # --- commands -----------------------------------------------------------------------

    def start(self, m: StartSession) -> BaseModel:
        policy_named(m.policy)
        session_id = m.session_id or f"s-{uuid.uuid4().hex[:10]}"
        if session_id in self.live:
            return ErrorReply(code="bad_answer", message=f"session {session_id} exists")
        state = replay(r.event for r in self.store.read(m.learner))
        if state.game and state.game != m.game:
            message = f"learner {m.learner!r} learns {state.game}, not {m.game}: pick another name"
            return ErrorReply(code="bad_answer", message=message)
        self.live[session_id] = Live(state)
        events = start_events(
            session_id=session_id,
            learner=m.learner,
            game=m.game,
            policy=m.policy,
            seed=m.seed,
            params=m.params,
            teacher=m.teacher,
        )
        self._commit(session_id, events)
        for other, live in self.live.items():  # a learner is taught in one session at once
            if other != session_id and live.state.learner == m.learner:
                live.ask, live.paused_by = None, "teacher"
        self._prepare(session_id)
        return self.info(session_id)

    def _find(self, session_id: str | None, learner: str | None) -> str | None:
        if session_id:
            return session_id if session_id in self.live else None
        mine = [
            k for k, v in self.live.items() if v.state.learner == learner and v.status != "finished"
        ]
        return mine[-1] if mine else None

    def resume(self, m: ResumeSession) -> BaseModel:
        session_id = self._find(m.session_id, m.learner)
        if session_id is None:
            return ErrorReply(code="unknown_session", message="no such unfinished session")
        live = self.live[session_id]
        if live.status == "paused":
            if live.paused_by == "robot" and not self.robot_alive:
                return ErrorReply(code="robot_unavailable", message=NO_ROBOT)
            self._resume(session_id, "the teacher resumed")
        return self.info(session_id)

    def pause(self, m: PauseSession) -> BaseModel:
        if m.session_id not in self.live:
            return ErrorReply(code="unknown_session", message=f"no session {m.session_id}")
        if self.live[m.session_id].status == "running":
            self._pause(m.session_id, "teacher")
        return self.info(m.session_id)

    def pending(self, m: GetPending) -> BaseModel:
        if m.session_id not in self.live:
            return ErrorReply(code="unknown_session", message=f"no session {m.session_id}")
        live = self.live[m.session_id]
        return PendingQuestion(
            session=self.info(m.session_id), question=live.ask if live.status == "running" else None
        )

    def answer(self, m: AnswerQuestion) -> BaseModel:
        live = self.live.get(m.session_id)
        if live is None:
            return ErrorReply(code="unknown_session", message=f"no session {m.session_id}")
        if live.ask is None or m.correlation_id != live.ask.correlation_id:
            return self._stale(m, live)
        ask = live.ask
        answer = m.answer
        try:
            if ask.robot_observes and isinstance(answer, Inform) and answer.demonstration:
                board = self.robot.observe()
                answer = answer.model_copy(
                    update={
                        "demonstration": answer.demonstration.model_copy(update={"board": board})
                    }
                )
            timings = {
                "decide_ms": live.decide_ms,
                "answer_ms": (self.clock() - live.asked_at) * 1e3,
            }
            images = (_digest(ask.image_png_b64),) if ask.image_png_b64 else ()
            events = decide_answer(live.state, ask.question, answer, timings, images)
        except RobotUnavailable as error:
            self._pause(m.session_id, "robot")
            return ErrorReply(code="robot_unavailable", message=str(error))
        except AnswerError as error:
            return ErrorReply(code="bad_answer", message=str(error))
        if ask.robot_observes:
            events = [replace_source(e) for e in events]
        finished = isinstance(ask.question.act, Finish)
        reason = finish_reason(live.state)
        if finished:
            events.append(SessionFinished(session_id=m.session_id, reason=reason))
        live.ask = None
        self._commit(m.session_id, events)
        if finished:
            self.publish(
                self.k_status(m.session_id),
                SessionStatus(session_id=m.session_id, status="finished", reason=reason),
            )
        else:
            self._prepare(m.session_id)
        return AnswerAccepted(correlation_id=m.correlation_id, status=live.status)

    def _stale(self, m: AnswerQuestion, live: Live) -> BaseModel:
        head, _, turn = m.correlation_id.rpartition(".")
        if head == m.session_id and turn.isdigit() and int(turn) < live.state.turn:
            return AnswerAccepted(
                correlation_id=m.correlation_id, duplicate=True, status=live.status
            )
        if live.status != "running":
            return ErrorReply(
                code="paused" if live.status == "paused" else "finished",
                message=f"session {m.session_id} is {live.status}",
            )
        return ErrorReply(
            code="unknown_correlation", message=f"{m.correlation_id} is not the question asked"
        )

    # --- the robot coming and going -----------------------------------------------------

    def robot_changed(self, alive: bool) -> None:
        self.robot_alive = alive
        for session_id, live in list(self.live.items()):
            if not self._needs_robot(live):
                continue
            if not alive and live.status == "running":
                log.warning("%s: robotd went away; pausing", session_id)
                self._pause(session_id, "robot")
            elif alive and live.status == "paused" and live.paused_by == "robot":
                log.info("%s: robotd is back; going on", session_id)
                self._resume(session_id, "robotd is back")


def replace_source(event: Event) -> Event:
    """A demonstration dialogd read back through the camera says so."""
    if isinstance(event, DemonstrationObserved):
        return event.model_copy(update={"source": "camera"})
    return event


def _digest(png_b64: str) -> str:
    return "sha256:" + hashlib.sha256(png_b64.encode()).hexdigest()[:16]

"""The one session engine: start, resume, answer, pause, and the robot coming and going.

dialogd is this engine behind Zenoh; `showme teach --in-process`, `eval`, the regression
recorder and the benches are this engine with memory adapters. Every command takes a wire
message and returns the wire reply. A turn has one path: the answer is checked against the
question asked, the pure manager decides the events (the camera's board is an input of
that decision, never an edit after it), the exchange is committed in one transaction, the
next question is decided and published, and only then are the committed events published.

What is known about a session lives in its events: a pause says who must come back
(`SessionPaused.cause`), so a restarted engine knows it as well as the one that paused.
Finished sessions leave memory; the live ones are one per learner at most.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from pydantic import BaseModel

from showme.schema.acts import Inform
from showme.schema.board import Board
from showme.schema.events import (
    Event,
    PauseCause,
    SessionFinished,
    SessionPaused,
    SessionResumed,
    SessionStarted,
)
from showme.schema.game import UnknownGameError, game_spec
from showme.schema.ports import Robot, RobotUnavailable
from showme.schema.wire import (
    AnswerAccepted,
    AnswerQuestion,
    AskQuestion,
    CommittedEvent,
    ErrorReply,
    GetPending,
    ListSessions,
    PauseSession,
    PendingQuestion,
    ReadStream,
    ResumeSession,
    SessionInfo,
    SessionList,
    SessionStatus,
    StartSession,
    StreamEvents,
)
from showme.service.dialog.manager import AnswerError, decide_answer, decide_next_question
from showme.service.dialog.policies import UnknownPolicyError, policy_named
from showme.service.knowledge.learner import LearnerState
from showme.service.sessions.learners import commit, load_learner
from showme.service.sessions.ports import Clock, Publisher, SessionIds
from showme.service.sessions.questions import RobotView, ask_for, image_digest, turn_of
from showme.service.store import EventStore, SessionSummary
from showme.service.store.leases import learner_lease

log = logging.getLogger("dialogd")
NO_ROBOT = "no robot present: waiting for robotd (or restart dialogd with --no-robot)"
REASONS: dict[str, str] = {"teacher": "paused by the teacher", "robot": NO_ROBOT}


@dataclass
class Live:
    """A session the engine is driving: the learner's state and the question it waits on."""

    state: LearnerState
    ask: AskQuestion | None = None
    asked_at: float = 0.0
    decide_ms: float = 0.0


class SessionEngine:
    def __init__(
        self,
        store: EventStore,
        *,
        robot: Robot | None,
        publisher: Publisher,
        clock: Clock,
        ids: SessionIds,
        holder: str = "",
    ) -> None:
        self.store, self.robot, self.publisher = store, robot, publisher
        self.clock, self.ids, self.holder = clock, ids, holder
        self.robot_alive = robot is not None
        self.live: dict[str, Live] = {}
        self._outbox: list[CommittedEvent] = []

    def handle(self, message: BaseModel) -> BaseModel:
        """Apply one command; committed events go out after the reply's question."""
        handlers: dict[type[Any], Callable[[Any], BaseModel]] = {
            StartSession: self.start,
            ResumeSession: self.resume,
            PauseSession: self.pause,
            GetPending: self.pending,
            AnswerQuestion: self.answer,
            ListSessions: self.list,
            ReadStream: self.read_stream,
        }
        handler = handlers.get(type(message))
        if handler is None:
            kind = getattr(message, "type", type(message).__name__)
            return ErrorReply(code="malformed", message=f"dialogd does not take {kind}")
        try:
            return handler(message)
        finally:
            self._flush()

    # --- loading and committing ---------------------------------------------------------

    def load_unfinished(self) -> None:
        """After a (re)start: take up every learner's latest session that is not finished.
        A session that cannot be loaded is reported and skipped, never fatal."""
        latest: dict[str, SessionSummary] = {}
        for row in self.store.sessions():
            latest[row.stream_id] = row
        for stream, row in latest.items():
            if row.status == "finished":
                continue
            try:
                self._take(stream, row.session_id)
            except (UnknownGameError, UnknownPolicyError, ValueError) as error:
                log.warning(
                    "session %s of %s cannot run here, skipped: %s", row.session_id, stream, error
                )
        self._flush()

    def _held_elsewhere(self, learner: str) -> str | None:
        """Another live process teaching this learner (its lease), if one is."""
        holder = self.store.lease_holder(learner_lease(learner))
        return holder if holder not in (None, self.holder) else None

    def _take(self, learner: str, session_id: str) -> Live | None:
        """Load the learner and drive its unfinished session `session_id` from here on,
        unless a live process holds it: its session is not interrupted, only elsewhere."""
        if self._held_elsewhere(learner):
            return None
        state = load_learner(self.store, learner)
        if state.session_id != session_id or state.status not in ("running", "paused"):
            return None
        game_spec(state.game)
        policy_named(state.policy)
        live = self.live[session_id] = Live(state)
        if state.status == "running":
            self._commit(
                live,
                [SessionResumed(session_id=session_id, reason="resumed after an interruption")],
            )
            self._prepare(live)
        elif state.paused_by == "robot" and self.robot_alive:
            self._resume(live, "robotd is back")
        log.info("took up %s (%s, turn %d)", session_id, live.state.status, live.state.turn)
        return live

    def _get(self, session_id: str) -> Live | None:
        """The session if it is live, or the store's unfinished session of that id."""
        live = self.live.get(session_id)
        if live is not None:
            return live
        row = self.store.session(session_id)
        if row is None or row.status == "finished":
            return None
        return self._take(row.stream_id, session_id)

    def _commit(self, live: Live, events: Sequence[Event]) -> None:
        first = events[0]
        learner = first.learner if isinstance(first, SessionStarted) else live.state.learner
        before = live.state.version
        live.state = commit(self.store, learner, live.state, events)
        self._outbox += [
            CommittedEvent(
                learner=learner, session_id=e.session_id, stream_version=before + i, event=e
            )
            for i, e in enumerate(events, 1)
        ]

    def _flush(self) -> None:
        outbox, self._outbox = self._outbox, []
        for committed in outbox:
            self.publisher.committed(committed)

    def info(self, live: Live) -> SessionInfo:
        s = live.state
        status = s.status if s.status in ("running", "paused", "finished") else "new"
        return SessionInfo(
            session_id=s.session_id or "",
            learner=s.learner,
            game=s.game,
            policy=s.policy,
            status=status,
            turn=s.turn,
            reason=REASONS.get(s.paused_by or "teacher") if status == "paused" else None,
        )

    # --- questions, pauses ----------------------------------------------------------------

    def _view(self) -> RobotView:
        return RobotView(self.robot, self.robot_alive)

    def _prepare(self, live: Live) -> None:
        """Decide the next question and publish it; a robot that is away pauses instead."""
        started = self.clock()
        question = decide_next_question(live.state)
        live.decide_ms = (self.clock() - started) * 1e3
        try:
            live.ask = ask_for(live.state, question, self._view())
        except RobotUnavailable as error:
            log.warning("%s: %s", live.state.session_id, error)
            self._pause(live, "robot")
            return
        live.asked_at = self.clock()
        self.publisher.question(live.ask)

    def _status(self, live: Live, reason: str) -> None:
        s = live.state
        status = SessionStatus(session_id=s.session_id or "", status=s.status, reason=reason)
        self.publisher.status(status)

    def _pause(self, live: Live, cause: PauseCause, reason: str | None = None) -> None:
        live.ask = None
        reason = reason or REASONS[cause]
        if live.state.status == "running":
            sid = live.state.session_id or ""
            self._commit(live, [SessionPaused(session_id=sid, reason=reason, cause=cause)])
        self._status(live, reason)

    def _resume(self, live: Live, reason: str) -> None:
        self._commit(live, [SessionResumed(session_id=live.state.session_id or "", reason=reason)])
        self._status(live, reason)
        self._prepare(live)

    def _finish(self, live: Live, events: Sequence[Event]) -> None:
        reasons = [e.reason for e in events if isinstance(e, SessionFinished)]
        self._status(live, reasons[-1] if reasons else "finished")
        self.live.pop(live.state.session_id or "", None)

    # --- commands -----------------------------------------------------------------------

    def start(self, m: StartSession) -> BaseModel:
        try:
            game_spec(m.game)
            policy_named(m.policy)
        except UnknownGameError as error:
            return ErrorReply(code="unknown_game", message=str(error))
        except UnknownPolicyError as error:
            return ErrorReply(code="unknown_policy", message=str(error))
        session_id = m.session_id or self.ids.new()
        if session_id in self.live or self.store.session(session_id) is not None:
            return ErrorReply(code="session_exists", message=f"session {session_id} exists")
        elsewhere = self._held_elsewhere(m.learner)
        if elsewhere:
            who = elsewhere.rsplit(":", 1)[0]
            message = f"learner {m.learner!r} is being taught by {who}: wait, or pick another"
            return ErrorReply(code="conflict", message=message)
        current = self._live_of(m.learner)
        state = current.state if current else load_learner(self.store, m.learner)
        if state.game and state.game != m.game:
            message = f"learner {m.learner!r} learns {state.game}, not {m.game}: pick another name"
            return ErrorReply(code="learner_mismatch", message=message)
        events: list[Event] = []
        if state.status in ("running", "paused"):  # a learner is taught in one session at a time
            reason = f"superseded by session {session_id}"
            events.append(SessionFinished(session_id=state.session_id or "", reason=reason))
            if current is not None:
                current.ask = None
                self.live.pop(current.state.session_id or "", None)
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
            )
        )
        live = self.live[session_id] = Live(state)
        self._commit(live, events)
        for ended in events[:-1]:  # tell whoever waits on the superseded session
            reason = getattr(ended, "reason", "")
            self.publisher.status(
                SessionStatus(session_id=ended.session_id, status="finished", reason=reason)
            )
        self._prepare(live)
        return self.info(live)

    def _live_of(self, learner: str) -> Live | None:
        return next((v for v in self.live.values() if v.state.learner == learner), None)

    def _current(self, learner: str) -> Live | None:
        """The learner's unfinished session, live or taken up from the store."""
        live = self._live_of(learner)
        if live is not None:
            return live
        state = load_learner(self.store, learner)
        if state.session_id and state.status in ("running", "paused"):
            return self._take(learner, state.session_id)
        return None

    def resume(self, m: ResumeSession) -> BaseModel:
        live = self._get(m.session_id) if m.session_id else self._current(m.learner or "")
        if live is None:
            return ErrorReply(code="unknown_session", message="no such unfinished session")
        if live.state.status == "paused":
            if live.state.paused_by == "robot" and not self.robot_alive:
                return ErrorReply(code="robot_unavailable", message=NO_ROBOT)
            self._resume(live, "the teacher resumed")
        return self.info(live)

    def pause(self, m: PauseSession) -> BaseModel:
        live = self._get(m.session_id)
        if live is None:
            return self._unknown(m.session_id)
        if live.state.status == "running":
            self._pause(live, "teacher", m.reason)
        return self.info(live)

    def pending(self, m: GetPending) -> BaseModel:
        live = self._get(m.session_id)
        if live is None:
            row = self.store.session(m.session_id)
            if row is None:
                return self._unknown(m.session_id)
            return PendingQuestion(session=_info_of_row(row))
        running = live.state.status == "running"
        return PendingQuestion(session=self.info(live), question=live.ask if running else None)

    def answer(self, m: AnswerQuestion) -> BaseModel:
        live = self._get(m.session_id)
        if live is None:
            return self._answer_to_gone(m)
        ask = live.ask
        if ask is None or m.correlation_id != ask.correlation_id:
            return self._stale(m, live)
        try:
            observed = self._observe(ask, m)
            events = decide_answer(
                live.state,
                ask.question,
                m.answer,
                observed=observed,
                timings={
                    "decide_ms": live.decide_ms,
                    "answer_ms": (self.clock() - live.asked_at) * 1e3,
                },
                images=(image_digest(ask.image_png_b64),) if ask.image_png_b64 else (),
            )
        except RobotUnavailable as error:
            self._pause(live, "robot")
            return ErrorReply(code="robot_unavailable", message=str(error))
        except AnswerError as error:
            return ErrorReply(code="bad_answer", message=str(error))
        live.ask = None
        self._commit(live, events)
        if live.state.status == "finished":
            self._finish(live, events)
        else:
            self._prepare(live)
        return AnswerAccepted(correlation_id=m.correlation_id, status=self.info(live).status)

    def _observe(self, ask: AskQuestion, m: AnswerQuestion) -> Board | None:
        """The demonstration as the camera sees it, when the robot is to read it."""
        if not (ask.robot_observes and isinstance(m.answer, Inform) and m.answer.demonstration):
            return None
        if self.robot is None:
            raise RobotUnavailable("no robot to read the demonstration")
        return self.robot.observe()

    def _stale(self, m: AnswerQuestion, live: Live) -> BaseModel:
        turn = turn_of(m.correlation_id, m.session_id)
        status = self.info(live).status
        if turn is not None and turn < live.state.turn:
            return AnswerAccepted(correlation_id=m.correlation_id, duplicate=True, status=status)
        if status != "running":
            code = "paused" if status == "paused" else "finished"
            return ErrorReply(code=code, message=f"session {m.session_id} is {status}")
        return ErrorReply(
            code="unknown_correlation", message=f"{m.correlation_id} is not the question asked"
        )

    def _answer_to_gone(self, m: AnswerQuestion) -> BaseModel:
        """An answer repeated after its session finished is acknowledged, not an error."""
        row = self.store.session(m.session_id)
        if row is None:
            return self._unknown(m.session_id)
        if turn_of(m.correlation_id, m.session_id) is not None:
            return AnswerAccepted(
                correlation_id=m.correlation_id, duplicate=True, status="finished"
            )
        return ErrorReply(code="finished", message=f"session {m.session_id} is finished")

    def _unknown(self, session_id: str) -> ErrorReply:
        return ErrorReply(code="unknown_session", message=f"no session {session_id}")

    def list(self, m: ListSessions) -> BaseModel:
        rows = []
        for row in self.store.sessions(learner=m.learner):
            live = self.live.get(row.session_id)
            rows.append(self.info(live) if live else _info_of_row(row))
        return SessionList(sessions=tuple(rows))

    def read_stream(self, m: ReadStream) -> BaseModel:
        events = tuple(r.event for r in self.store.read(m.learner))
        return StreamEvents(learner=m.learner, events=events)

    # --- the robot coming and going -----------------------------------------------------

    def robot_changed(self, alive: bool) -> None:
        self.robot_alive = alive and self.robot is not None
        view = self._view()
        for live in list(self.live.values()):
            s = live.state
            if not view.on_board(s.game):
                continue
            if not alive and s.status == "running":
                log.warning("%s: robotd went away; pausing", s.session_id)
                self._pause(live, "robot")
            elif alive and s.status == "paused" and s.paused_by == "robot":
                log.info("%s: robotd is back; going on", s.session_id)
                self._resume(live, "robotd is back")
        self._flush()


def _info_of_row(row: SessionSummary) -> SessionInfo:
    status = {"active": "running"}.get(row.status, row.status)
    return SessionInfo(
        session_id=row.session_id,
        learner=row.learner,
        game=row.game,
        policy=row.policy,
        status=status if status in ("running", "paused", "finished") else "paused",
        turn=row.turns,
        reason=row.reason,
    )

"""The one session engine: start, resume, answer, pause, and the robot and teachers
coming and going. The engine holds what is live and the one way to commit and to ask;
the commands live beside it, each in its module: opening and pausing sessions
(`opening.py`), the turn (`turns.py`), the robot and the teachers coming and going
(`presence.py`), hosted games (`games_hosted.py`).

dialogd is this engine behind Zenoh; `showme teach --in-process`, `eval`, the regression
recorder and the benches are this engine with memory adapters. Every command takes a wire
message (and the identity that sent it) and returns the wire reply. A command is checked
in full before anything is written (`checks.py`). A turn has one path: the answer is
matched to the question asked, the pure manager decides the events (the camera's board is
an input of that decision, never an edit after it), the exchange is committed in one
transaction, the next question is decided and published, and only then the committed
events are published.

dialogd applies the commands of different learners on different threads (one learner's
always on the same one, `service/daemon/serving.py`): what one command builds up (its
outbox of committed events, its turn's step times) is the calling thread's, the live
sessions are read as a copy, and the one robot board is lent under a lock.

What is known about a session lives in its events: a pause says who must come back
(`SessionPaused.cause`), so a restarted engine knows it as well as the one that paused.
A learner belongs to the identity that first taught it. Finished sessions leave memory.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable, Sequence
from typing import Any

from pydantic import BaseModel

from showme.schema.events import (
    Event,
    PauseCause,
    SessionFinished,
    SessionPaused,
    SessionResumed,
    SessionStarted,
)
from showme.schema.game import game_spec
from showme.schema.keys import DEFAULT_IDENTITY
from showme.schema.ports import Robot, RobotUnavailable
from showme.schema.wire import (
    AnswerQuestion,
    CommittedEvent,
    ErrorReply,
    GetPending,
    ListSessions,
    PauseSession,
    Place,
    ReadStream,
    ResumeSession,
    SessionList,
    SessionStatus,
    StartSession,
    StreamEvents,
)
from showme.service.dialog.manager import decide_next_question
from showme.service.dialog.policies import policy_named
from showme.service.sessions import board, opening, presence, turns
from showme.service.sessions.checks import ANY_GAME, command_refusal
from showme.service.sessions.games import GameNames
from showme.service.sessions.games_hosted import HostedGames, RobotMoves
from showme.service.sessions.learners import commit, load_learner
from showme.service.sessions.live import REASONS, Live, info_of_row
from showme.service.sessions.policy_file import shipped_policies
from showme.service.sessions.ports import Clock, Publisher, SessionIds
from showme.service.sessions.presence import Owns
from showme.service.sessions.questions import RobotView, ask_for
from showme.service.store import EventStore
from showme.service.store.leases import learner_lease

log = logging.getLogger("dialogd")
TEACHER_GRACE_S = 30.0
"""How long a session waits for a teacher whose client vanished before it pauses."""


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
        teacher_grace_s: float = TEACHER_GRACE_S,
        games: GameNames = ANY_GAME,
        moves: RobotMoves | None = None,
    ) -> None:
        self.store, self.robot, self.publisher = store, robot, publisher
        self.games = games
        """Which games a StartSession may name: any file locally, registered ones in dialogd."""
        self.clock, self.ids, self.holder = clock, ids, holder
        self.robot_alive = robot is not None
        self.teacher_grace_s = teacher_grace_s
        self.live: dict[str, Live] = {}
        self.teachers: dict[str, set[str]] = {}
        self.teacher_gone_at: dict[str, float] = {}
        self._owners: dict[str, str] = {}
        self.turn_steps: list[dict[str, float]] | None = None
        """Where each answered turn's step times go, when someone measures them."""
        self._mine = threading.local()
        """The calling thread's outbox: (owner, learner, version before, events) of each
        commit not yet published; and the step times of the turn it answered last."""
        self.board = board.BoardLoan()
        """Which question's demonstration the robot's board is lent to (`board.py`)."""
        self.board_lock = threading.Lock()
        """Held while a disc is placed: the loan is checked and taken with the board."""
        self.hosted = HostedGames(self, moves)
        """Games against the robot; `moves` searches its moves (default: in this thread)."""

    def handle(self, message: BaseModel, caller: str = DEFAULT_IDENTITY) -> BaseModel:
        """Apply one command from `caller`; committed events go out after its question."""
        handlers: dict[type[Any], Callable[[Any, str], BaseModel]] = {
            StartSession: self.start,
            ResumeSession: self.resume,
            PauseSession: self.pause,
            GetPending: self.pending,
            AnswerQuestion: self.answer,
            ListSessions: self.list,
            ReadStream: self.read_stream,
            Place: self.place,
            **self.hosted.handlers(),
        }
        handler = handlers.get(type(message))
        if handler is None:
            kind = getattr(message, "type", type(message).__name__)
            return ErrorReply(code="malformed", message=f"dialogd does not take {kind}")
        refusal = command_refusal(message)
        if refusal is not None:
            return refusal
        self._mine.steps = None
        try:
            return handler(message, caller)
        finally:
            flushing = self.clock()
            self.flush()
            steps = self.last_turn_steps()
            if steps is not None:
                steps["publish_ms"] = (self.clock() - flushing) * 1e3

    def record_turn(self, steps: dict[str, float]) -> None:
        """Keep a turn's step times, when someone measures them (`turn_steps`)."""
        if self.turn_steps is not None:
            self.turn_steps.append(steps)
            self._mine.steps = steps

    def last_turn_steps(self) -> dict[str, float] | None:
        """The step times of the turn this thread's last command answered, if measured."""
        steps: dict[str, float] | None = getattr(self._mine, "steps", None)
        return steps

    def lives(self) -> list[Live]:
        """The live sessions now, as a copy: another thread may start one meanwhile."""
        return list(self.live.values())

    def _outbox(self) -> list[tuple[str, str, int, tuple[Event, ...]]]:
        outbox: list[tuple[str, str, int, tuple[Event, ...]]] | None
        outbox = getattr(self._mine, "outbox", None)
        if outbox is None:
            outbox = self._mine.outbox = []
        return outbox

    # --- loading and committing ---------------------------------------------------------

    def load_unfinished(self) -> None:
        """After a (re)start: take up every learner's latest session that is not finished.
        A session that cannot be loaded is reported in one line and skipped, never fatal."""
        latest = {row.stream_id: row for row in self.store.sessions()}
        for stream, row in latest.items():
            if row.status == "finished":
                continue
            try:
                self.take(stream, row.session_id)
            except Exception as error:  # a stored session this code cannot run
                log.warning("skipped session %s of %r: %s", row.session_id, stream, error)
                self.live.pop(row.session_id, None)
        self.flush()

    def held_elsewhere(self, learner: str) -> str | None:
        """Another live process teaching this learner (its lease), if one is."""
        holder = self.store.lease_holder(learner_lease(learner))
        return holder if holder not in (None, self.holder) else None

    def take(self, learner: str, session_id: str) -> Live | None:
        """Drive the learner's unfinished session `session_id` from here on, unless a live
        process holds the learner: its session is not interrupted, only elsewhere."""
        if self.held_elsewhere(learner):
            return None
        state = load_learner(self.store, learner)
        if state.session_id != session_id or state.status not in ("running", "paused"):
            return None
        game_spec(state.game)
        policy_named(state.policy, shipped_policies())
        live = self.live[session_id] = Live(state)
        if state.status == "running":
            reason = "resumed after an interruption"
            self.commit(live, [SessionResumed(session_id=session_id, reason=reason)])
            self.prepare(live)
        elif state.paused_by == "robot" and self.robot_alive:
            self.resume_live(live, "robotd is back")
        log.info("took up %s (%s, turn %d)", session_id, live.status, live.state.turn)
        return live

    def get(self, session_id: str) -> Live | None:
        """The session if it is live, or the store's unfinished session of that id."""
        live = self.live.get(session_id)
        if live is not None:
            return live
        row = self.store.session(session_id)
        if row is None or row.status == "finished":
            return None
        return self.take(row.stream_id, session_id)

    def commit(self, live: Live, events: Sequence[Event]) -> None:
        """Append `events` after the session's state; they wait in the outbox, as they
        were committed, until `flush` (after the next question) builds and publishes them."""
        first = events[0]
        learner = first.learner if isinstance(first, SessionStarted) else live.state.learner
        before = live.state.version
        live.state = commit(self.store, learner, live.state, events)
        if live.state.owner:  # a learner's owner never changes: `owner_of` need not fold
            self._owners.setdefault(learner, live.state.owner)
        self._outbox().append((live.owner, learner, before, tuple(events)))

    def flush(self) -> None:
        mine = self._outbox()
        outbox = mine[:]
        mine.clear()
        for owner, learner, before, events in outbox:
            for version, e in enumerate(events, before + 1):
                committed = CommittedEvent.of(learner, e.session_id, version, e)
                self.publisher.committed(owner, committed)

    def owner_of(self, learner: str) -> str:
        """The identity a learner belongs to ('' for a learner nobody has taught)."""
        if learner not in self._owners:
            owner = load_learner(self.store, learner).owner
            if not owner:
                return ""
            self._owners[learner] = owner
        return self._owners[learner]

    def forbidden(self, live: Live | None, caller: str) -> ErrorReply | None:
        if live is not None and live.owner != caller:
            return ErrorReply(
                code="forbidden", message=f"session {live.session_id} is not {caller}'s"
            )
        return None

    # --- questions, pauses ----------------------------------------------------------------

    def view(self) -> RobotView:
        return RobotView(self.robot, self.robot_alive)

    def prepare(self, live: Live) -> None:
        """Decide the next question and publish it; a robot that is away pauses instead."""
        started = self.clock()
        question = decide_next_question(live.state, shipped_policies())
        live.decide_ms = (self.clock() - started) * 1e3
        try:
            live.ask = ask_for(live.state, question, self.view())
        except RobotUnavailable as error:
            log.warning("%s: %s", live.session_id, error)
            self.pause_live(live, "robot")
            return
        live.asked_at = self.clock()
        self.publisher.question(live.owner, live.ask)

    def status(self, live: Live, reason: str) -> None:
        status = SessionStatus(session_id=live.session_id, status=live.status, reason=reason)
        self.publisher.status(live.owner, status)

    def pause_live(self, live: Live, cause: PauseCause, reason: str | None = None) -> None:
        live.ask = None
        reason = reason or REASONS[cause]
        if live.state.status == "running":
            paused = SessionPaused(session_id=live.session_id, reason=reason, cause=cause)
            self.commit(live, [paused])
        self.status(live, reason)

    def resume_live(self, live: Live, reason: str) -> None:
        self.commit(live, [SessionResumed(session_id=live.session_id, reason=reason)])
        self.status(live, reason)
        self.prepare(live)

    def finish_live(self, live: Live, events: Sequence[Event]) -> None:
        reasons = [e.reason for e in events if isinstance(e, SessionFinished)]
        self.status(live, reasons[-1] if reasons else "finished")
        self.forget(live.session_id)

    def forget(self, session_id: str) -> None:
        self.live.pop(session_id, None)
        self.teachers.pop(session_id, None)
        self.teacher_gone_at.pop(session_id, None)

    # --- session commands -------------------------------------------------------------

    def start(self, m: StartSession, caller: str) -> BaseModel:
        return opening.start(self, m, caller)

    def current(self, learner: str) -> Live | None:
        """The learner's unfinished session, live or taken up from the store."""
        return opening.current(self, learner)

    def resume(self, m: ResumeSession, caller: str) -> BaseModel:
        return opening.resume(self, m, caller)

    def pause(self, m: PauseSession, caller: str) -> BaseModel:
        return opening.pause(self, m, caller)

    def place(self, m: Place, caller: str) -> BaseModel:
        return board.place(self, m, caller)

    def pending(self, m: GetPending, caller: str) -> BaseModel:
        return turns.pending(self, m, caller)

    def answer(self, m: AnswerQuestion, caller: str) -> BaseModel:
        return turns.answer(self, m, caller)

    def stored_info(self, session_id: str, caller: str) -> BaseModel:
        """A session nobody drives (finished, or unknown), as the store has it."""
        row = self.store.session(session_id)
        if row is None:
            return self.unknown(session_id)
        if self.owner_of(row.stream_id) not in ("", caller):
            return ErrorReply(code="forbidden", message=f"session {session_id} is not {caller}'s")
        return info_of_row(row)

    def unknown(self, session_id: str) -> ErrorReply:
        shown = session_id if len(session_id) <= 64 else session_id[:64] + "..."
        return ErrorReply(code="unknown_session", message=f"no session {shown}")

    def list(self, m: ListSessions, caller: str) -> BaseModel:
        rows = []
        for row in self.store.sessions(learner=m.learner):
            if self.owner_of(row.stream_id) not in ("", caller):
                continue
            live = self.live.get(row.session_id)
            rows.append(live.info() if live else info_of_row(row))
        return SessionList(sessions=tuple(rows))

    def read_stream(self, m: ReadStream, caller: str) -> BaseModel:
        owner = self.owner_of(m.learner)
        if owner and owner != caller:
            return ErrorReply(code="forbidden", message=f"learner {m.learner!r} is not {caller}'s")
        events = tuple(r.event for r in self.store.read(m.learner))
        return StreamEvents(learner=m.learner, events=events)

    # --- the robot and the teachers coming and going (`presence`) -------------------------

    def robot_changed(self, alive: bool, owns: Owns = presence.every_learner) -> None:
        """The robot came or went: the sessions of the learners `owns` pause or go on."""
        presence.robot_changed(self, alive, owns)

    def teacher_seen(
        self, session_id: str, token: str, present: bool, identity: str = DEFAULT_IDENTITY
    ) -> None:
        """A teacher's client for `session_id` appeared or vanished (its liveliness token)."""
        presence.teacher_seen(self, session_id, token, present, identity)

    def tick(self, owns: Owns = presence.every_learner) -> None:
        """Pause the sessions (of the learners `owns`) whose teachers have been gone longer
        than the grace period."""
        presence.tick(self, owns)

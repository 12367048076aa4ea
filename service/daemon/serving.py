"""dialogd's side of the bus: queries in, the engine's work done in order, replies out.

Zenoh delivers queries on its own threads; they are weighed and counted in there
(`admission.py`) and queued, and one worker applies them in order, so the engine has one
writer and robot requests are never made from inside a Zenoh callback. The robot's move
searches run in worker processes (`searches.py`): a learner waits for its move, every
other learner goes on.
"""

from __future__ import annotations

import logging
import queue
import threading
import time
from dataclasses import dataclass
from typing import Any

from pydantic import BaseModel

from showme.bus import Bus
from showme.schema.wire import (
    AskQuestion,
    CommittedEvent,
    ErrorReply,
    GetGame,
    ListSessions,
    ReadStream,
    SessionStatus,
    WireError,
    decode,
    encode,
)
from showme.service.daemon.admission import Admission
from showme.service.daemon.searches import BackgroundSearches, SearchesFull
from showme.service.sessions.checks import MAX_PAYLOAD_BYTES
from showme.service.sessions.engine import SessionEngine
from showme.service.sessions.games_hosted import SearchPending
from showme.service.sessions.writers import DaemonLease

log = logging.getLogger("dialogd")
RECHECK_S = 2.0
"""How often an absent robot is looked for again."""


COMMAND_OF = {
    "StartSession": "start",
    "ResumeSession": "resume",
    "ListSessions": "list",
    "PauseSession": "pause",
    "GetPending": "pending",
    "AnswerQuestion": "answer",
    "ReadStream": "stream",
    "StartGame": "game-start",
    "GetGame": "game",
    "PlayMove": "game-move",
    "JudgeClaim": "game-judge",
    "Place": "place",
}
"""Which of dialogd's keys takes each request (`schema/keys.py`)."""


class BusPublisher:
    """The engine's publisher on Zenoh: questions and statuses per session, committed
    events per learner and session."""

    def __init__(self, bus: Bus) -> None:
        self.bus = bus

    def question(self, owner: str, ask: AskQuestion) -> None:
        self.bus.publish(self.bus.keys.question(ask.session_id, owner), ask)

    def status(self, owner: str, status: SessionStatus) -> None:
        self.bus.publish(self.bus.keys.status(status.session_id, owner), status)

    def committed(self, owner: str, event: CommittedEvent) -> None:
        self.bus.publish(self.bus.keys.events(event.learner, event.session_id, owner), event)


@dataclass(frozen=True)
class Parked:
    """A command waiting for its learner's move search: the query to answer, and what to
    apply once the move is found (the command itself, or `GetGame` after a commit)."""

    query: Any
    message: BaseModel
    caller: str


READS = (ListSessions, ReadStream)
"""Commands answered even while their learner's move is searched: they only read."""


class Dialogd:
    """The session engine behind Zenoh: `on_query` on Zenoh's threads, `run` on the one
    worker that applies every command and every robot or teacher coming and going."""

    def __init__(
        self,
        bus: Bus,
        engine: SessionEngine,
        lease: DaemonLease,
        searches: BackgroundSearches | None = None,
    ) -> None:
        self.bus, self.engine, self.lease, self.searches = bus, engine, lease, searches
        self.inbox: queue.Queue[tuple[str, Any]] = queue.Queue()
        self.admission = Admission()
        self.parked: dict[str, Parked] = {}
        self.lost: str | None = None
        """Why dialogd stopped serving (its lease was taken): it answers nothing more."""

    def on_query(self, query: Any) -> None:
        size = 0 if query.payload is None else len(query.payload)
        if size > MAX_PAYLOAD_BYTES:  # weighed before anything is queued or copied
            message = f"the message is too large: {size} bytes; dialogd reads {MAX_PAYLOAD_BYTES}"
            self._reply(query, ErrorReply(code="too_large", message=message))
            return
        caller = self.bus.keys.caller_of(str(query.key_expr))
        refusal = self.admission.admit(caller, size)
        if refusal is not None:
            self._reply(query, ErrorReply(code="busy", message=refusal))
            return
        self.inbox.put(("query", (query, caller, size, time.perf_counter())))

    def run(self, stop: threading.Event) -> None:
        last_tick = time.monotonic()
        while not stop.is_set() and self.lost is None:
            try:
                kind, item = self.inbox.get(timeout=0.5)
            except queue.Empty:
                kind, item = "idle", None
            if self.lost is not None:
                break
            try:
                self._act_on(kind, item)
                self.engine.tick()
                if time.monotonic() - last_tick > RECHECK_S:
                    last_tick = time.monotonic()
                    self._recheck_robot()
            except Exception:  # the one worker must outlive a bug: it is all dialogd does
                log.exception("dialogd's worker failed on a %s; it goes on", kind)

    def _act_on(self, kind: str, item: Any) -> None:
        if kind == "robot":
            self._robot_changed(bool(item))
        elif kind == "teacher":
            self._teacher_changed(*item)
        elif kind == "query":
            self._answer_query(*item)
        elif kind == "found":
            self._take_up(item)

    def move_found(self, learner: str) -> None:
        """A search ended (on its pool's thread): the learner's command goes on in turn."""
        self.inbox.put(("found", learner))

    def lose_lease(self, why: str) -> None:
        """Another process holds the store now: stop serving before anything more is done."""
        self.lost = why

    def _robot_changed(self, up: bool) -> None:
        """Act on robotd's token coming or going, once it is confirmed: a router may
        replay a token's removal when another client leaves, while robotd is still there."""
        if not up and self.bus.is_alive(self.bus.keys.alive("robotd"), timeout=1.0):
            log.info("robotd's token was withdrawn but robotd still answers: going on")
            return
        if up != self.engine.robot_alive or not up:
            self.engine.robot_changed(up)

    def _teacher_changed(self, key: str, up: bool) -> None:
        found = self.bus.keys.session_of_teacher(key)
        if found is not None:
            identity, session_id = found
            self.engine.teacher_seen(session_id, key, up, identity)

    def _recheck_robot(self) -> None:
        """While sessions wait for the robot, ask for its token now and then: a token's
        return can go unnoticed (seen with a router between), a query cannot."""
        waiting = any(v.state.paused_by == "robot" for v in self.engine.live.values())
        if waiting and self.bus.is_alive(self.bus.keys.alive("robotd"), timeout=0.5):
            log.info("robotd answers again")
            self.engine.robot_changed(True)

    def _answer_query(self, query: Any, caller: str, size: int, arrived: float) -> None:
        try:
            payload = b"" if query.payload is None else bytes(query.payload.to_bytes())
            message = decode(payload)
            command = str(query.key_expr).rsplit("/", 1)[-1]
            if COMMAND_OF.get(message.type) != command:
                raise WireError(f"a {message.type} is not sent to dialogd's {command!r} key")
        except WireError as error:
            log.warning("malformed payload on %s: %s", query.key_expr, error)
            self._reply(query, ErrorReply(code="malformed", message=str(error)))
            return
        finally:
            self.admission.done(caller, size)
        busy = self._searching_for(message)
        if busy is not None:
            text = f"the robot is choosing its move for learner {busy!r}: ask again in a moment"
            self._reply(query, ErrorReply(code="busy", message=text))
            return
        steps = self.engine.turn_steps
        before = len(steps) if steps is not None else 0
        began = time.perf_counter()  # receiving ends here: the wait in the inbox, decoding
        self._apply(Parked(query, message, caller))
        if steps is not None and len(steps) > before:
            steps[-1]["receive_ms"] = (began - arrived) * 1e3

    def _searching_for(self, message: BaseModel) -> str | None:
        """The learner `message` acts on, when its move is being searched."""
        if not self.parked or isinstance(message, READS):
            return None
        learner = getattr(message, "learner", None)
        session_id = getattr(message, "session_id", None)
        if not isinstance(learner, str) and isinstance(session_id, str):
            live = self.engine.live.get(session_id)
            row = None if live else self.engine.store.session(session_id)
            learner = live.state.learner if live else row.stream_id if row else None
        return learner if isinstance(learner, str) and learner in self.parked else None

    def _apply(self, work: Parked) -> None:
        """Apply a command and answer it, or park it while its learner's move is searched."""
        try:
            reply: BaseModel = self.engine.handle(work.message, work.caller)
        except SearchPending as pending:
            again = work.message if pending.rerun else GetGame(learner=pending.learner)
            self.parked[pending.learner] = Parked(work.query, again, work.caller)
            return
        except SearchesFull as error:
            reply = ErrorReply(code="busy", message=f"{error}: ask again in a moment")
        except Exception as error:  # a bug answers as an error and dialogd goes on
            log.exception("command on %s failed", work.query.key_expr)
            reply = ErrorReply(code="internal", message=f"{type(error).__name__}: {error}")
        self._reply(work.query, reply)

    def _take_up(self, learner: str) -> None:
        work = self.parked.pop(learner, None)
        if work is not None:
            self._apply(work)

    @staticmethod
    def _reply(query: Any, reply: BaseModel) -> None:
        query.reply(query.key_expr, encode(reply))
        query.drop()

"""dialogd's side of the bus: queries in, each learner's commands applied in order,
replies out.

Zenoh delivers queries on its own threads; they are weighed and counted in there
(`admission.py`) and queued. One router thread decodes each and hands it to the lane of
its learner (`lane_of`): a fixed number of worker threads, each applying its commands in
the order they came, so one learner's commands keep their order while other learners'
commands go on beside them (docs/design.md, section 8). The store takes one write at a
time (its writer connection's lock), so lanes overlap in everything but the commit. Robot
requests are never made from inside a Zenoh callback. The robot's move searches run in
worker processes (`searches.py`): a learner waits for its move, every other learner goes
on.
"""

from __future__ import annotations

import logging
import queue
import threading
import time
import zlib
from collections.abc import Callable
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
    Place,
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
LANES = 16
"""Worker threads that apply commands, each for the learners `lane_of` gives it (dialogd's
`--lanes`): with more, a slow learner holds up fewer others; every lane shares one
interpreter and one store writer, so more lanes add no throughput (docs/performance.md)."""
IDLE_S = 0.5
"""How often an idle lane pauses the sessions whose teachers have gone (`engine.tick`)."""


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


def lane_of(learner: str, lanes: int = LANES) -> int:
    """The lane that applies `learner`'s commands: the same one for as long as dialogd
    runs (a stable hash, not Python's salted `hash`)."""
    return zlib.crc32(learner.encode()) % lanes


class Lane:
    """One worker thread and its queue: applies, in order, what the router gives it."""

    def __init__(self, index: int, count: int, act: Callable[[Lane, str, Any], None]) -> None:
        self.index, self.count, self.act = index, count, act
        self.inbox: queue.Queue[tuple[str, Any]] = queue.Queue()
        self.thread = threading.Thread(target=self._run, name=f"lane-{index}", daemon=True)
        self.stop = threading.Event()

    def owns(self, learner: str) -> bool:
        return lane_of(learner, self.count) == self.index

    def _run(self) -> None:
        while not self.stop.is_set():
            try:
                kind, item = self.inbox.get(timeout=IDLE_S)
            except queue.Empty:
                kind, item = "idle", None
            self.act(self, kind, item)


class Dialogd:
    """The session engine behind Zenoh: `on_query` on Zenoh's threads, `run` on the router
    that decodes every command and hands it to its learner's lane, the lanes that
    apply them, and a control thread for the robot coming and going."""

    def __init__(
        self,
        bus: Bus,
        engine: SessionEngine,
        lease: DaemonLease,
        searches: BackgroundSearches | None = None,
        lanes: int = LANES,
    ) -> None:
        self.bus, self.engine, self.lease, self.searches = bus, engine, lease, searches
        self.inbox: queue.Queue[tuple[str, Any]] = queue.Queue()
        """What the router hands out in order: queries and teachers' tokens."""
        self.control: queue.Queue[bool] = queue.Queue()
        """robotd's token coming (True) or going (False)."""
        self.admission = Admission()
        self.lanes = [Lane(i, lanes, self._act_on) for i in range(lanes)]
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

    def robot_token(self, up: bool) -> None:
        """robotd's liveliness token came or went (on Zenoh's thread)."""
        self.control.put(up)

    def teacher_token(self, key: str, up: bool) -> None:
        """A teacher's token came or went: it goes through the router, after the commands
        that came before it, so a session's start is applied before its teacher is seen."""
        self.inbox.put(("teacher", (key, up)))

    def move_found(self, learner: str) -> None:
        """A search ended (on its pool's thread): the learner's command goes on in turn."""
        self._lane(learner).inbox.put(("found", learner))

    def lose_lease(self, why: str) -> None:
        """Another process holds the store now: stop serving before anything more is done."""
        self.lost = why

    def run(self, stop: threading.Event) -> None:
        """Route until `stop` (or the lease is lost); the lanes and the control thread
        run meanwhile and end with it."""
        for lane in self.lanes:
            lane.thread.start()
        control = threading.Thread(target=self._control, args=(stop,), name="robot", daemon=True)
        control.start()
        try:
            while not stop.is_set() and self.lost is None:
                try:
                    kind, item = self.inbox.get(timeout=IDLE_S)
                except queue.Empty:
                    continue
                try:
                    self._route(kind, item)
                except Exception:  # the router must outlive a bug: every command passes it
                    log.exception("dialogd's router failed on a %s; it goes on", kind)
        finally:
            for lane in self.lanes:
                lane.stop.set()
            for lane in self.lanes:
                lane.thread.join(timeout=5)
            control.join(timeout=5)

    def _route(self, kind: str, item: Any) -> None:
        if kind == "teacher":  # every lane sees it; the one that owns its session acts
            for lane in self.lanes:
                lane.inbox.put((kind, item))
            return
        query, caller, size, arrived = item
        try:
            payload = b"" if query.payload is None else bytes(query.payload.to_bytes())
            message = decode(payload)
            command = str(query.key_expr).rsplit("/", 1)[-1]
            if COMMAND_OF.get(message.type) != command:
                raise WireError(f"a {message.type} is not sent to dialogd's {command!r} key")
        except WireError as error:
            self.admission.done(caller, size)
            log.warning("malformed payload on %s: %s", query.key_expr, error)
            self._reply(query, ErrorReply(code="malformed", message=str(error)))
            return
        learner, known = self._learner_of(message)
        work = (Parked(query, message, caller), learner, known, size, arrived)
        self._lane(learner).inbox.put(("query", work))

    def _lane(self, learner: str) -> Lane:
        return self.lanes[lane_of(learner, len(self.lanes))]

    def _learner_of(self, message: BaseModel) -> tuple[str, bool]:
        """The learner a command acts on, which picks its lane: named, or that of its
        session (live, or as the store has it); and whether it is known. A session nobody
        knows yet goes to the lane of its id, a command of no learner to that of ''."""
        learner = getattr(message, "learner", None)
        if isinstance(learner, str):
            return learner, True
        session_id = getattr(message, "session_id", None)
        if isinstance(message, Place):
            session_id = (message.board_for or "").partition("#")[0].rpartition(".")[0]
        if not isinstance(session_id, str) or not session_id:
            return "", True
        live = self.engine.live.get(session_id)
        if live is not None:
            return live.state.learner, True
        row = self.engine.store.session(session_id)
        return (row.stream_id, True) if row is not None else (session_id, False)

    def _act_on(self, lane: Lane, kind: str, item: Any) -> None:
        """What a lane does with one item, on its thread; never raises."""
        if self.lost is not None:
            if kind == "query":
                self.admission.done(item[0].caller, item[3])
            return
        try:
            if kind == "query":
                self._answer_query(lane, *item)
            elif kind == "found":
                self._take_up(item)
            elif kind == "teacher":
                self._teacher_changed(lane, *item)
            elif kind == "robot":
                self.engine.robot_changed(bool(item), owns=lane.owns)
            self.engine.tick(owns=lane.owns)
        except Exception:  # a lane must outlive a bug: its learners have no other
            log.exception("dialogd's lane %d failed on a %s; it goes on", lane.index, kind)

    def _control(self, stop: threading.Event) -> None:
        """robotd coming and going, confirmed here (a confirmation waits up to a second)
        and then told to every lane, each for its own sessions; and, while sessions wait
        for the robot, a look for it now and then."""
        last_check = time.monotonic()
        while not stop.is_set() and self.lost is None:
            try:
                up: bool | None = self.control.get(timeout=IDLE_S)
            except queue.Empty:
                up = None
            try:
                if up is not None:
                    self._robot_changed(up)
                elif time.monotonic() - last_check > RECHECK_S:
                    last_check = time.monotonic()
                    self._recheck_robot()
            except Exception:
                log.exception("dialogd's robot watch failed; it goes on")

    def _robot_changed(self, up: bool) -> None:
        """Act on robotd's token coming or going, once it is confirmed: a router may
        replay a token's removal when another client leaves, while robotd is still there."""
        if not up and self.bus.is_alive(self.bus.keys.alive("robotd"), timeout=1.0):
            log.info("robotd's token was withdrawn but robotd still answers: going on")
            return
        if up != self.engine.robot_alive or not up:
            self._tell_lanes(up)

    def _tell_lanes(self, up: bool) -> None:
        self.engine.robot_alive = up and self.engine.robot is not None
        for lane in self.lanes:
            lane.inbox.put(("robot", up))

    def _teacher_changed(self, lane: Lane, key: str, up: bool) -> None:
        found = self.bus.keys.session_of_teacher(key)
        if found is None:
            return
        identity, session_id = found
        live = self.engine.live.get(session_id)
        if live is not None and lane.owns(live.state.learner):
            self.engine.teacher_seen(session_id, key, up, identity)

    def _recheck_robot(self) -> None:
        """While sessions wait for the robot, ask for its token now and then: a token's
        return can go unnoticed (seen with a router between), a query cannot."""
        waiting = any(v.state.paused_by == "robot" for v in self.engine.lives())
        if waiting and self.bus.is_alive(self.bus.keys.alive("robotd"), timeout=0.5):
            log.info("robotd answers again")
            self._tell_lanes(True)

    def _answer_query(
        self, lane: Lane, work: Parked, learner: str, known: bool, size: int, arrived: float
    ) -> None:
        if not known:  # its session may have started on its learner's lane meanwhile
            learner, known = self._learner_of(work.message)
            if known and not lane.owns(learner):
                item = (work, learner, known, size, arrived)
                self._lane(learner).inbox.put(("query", item))
                return
        self.admission.done(work.caller, size)
        if learner in self.parked and not isinstance(work.message, READS):
            text = f"the robot is choosing its move for learner {learner!r}: ask again in a moment"
            self._reply(work.query, ErrorReply(code="busy", message=text))
            return
        waited_ms = (time.perf_counter() - arrived) * 1e3
        step = self._apply(work)
        if step is not None:
            step["receive_ms"] = waited_ms

    def _apply(self, work: Parked) -> dict[str, float] | None:
        """Apply a command and answer it, or park it while its learner's move is searched;
        the turn's step times, when it answered a question and someone measures them."""
        step = None
        try:
            reply: BaseModel = self.engine.handle(work.message, work.caller)
            step = self.engine.last_turn_steps()
        except SearchPending as pending:
            again = work.message if pending.rerun else GetGame(learner=pending.learner)
            self.parked[pending.learner] = Parked(work.query, again, work.caller)
            return None
        except SearchesFull as error:
            reply = ErrorReply(code="busy", message=f"{error}: ask again in a moment")
        except Exception as error:  # a bug answers as an error and dialogd goes on
            log.exception("command on %s failed", work.query.key_expr)
            reply = ErrorReply(code="internal", message=f"{type(error).__name__}: {error}")
        self._reply(work.query, reply)
        return step

    def _take_up(self, learner: str) -> None:
        work = self.parked.pop(learner, None)
        if work is not None:
            self._apply(work)

    @staticmethod
    def _reply(query: Any, reply: BaseModel) -> None:
        query.reply(query.key_expr, encode(reply))
        query.drop()

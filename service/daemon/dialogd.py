"""dialogd: the session engine (`showme.service.sessions`) behind Zenoh.

`bootstrap` wires the store, the bus, the robot and the clock once; everything a command
does is the engine's. A teacher may take as long as they like: dialogd never times out a
question, it just keeps it pending.
"""

from __future__ import annotations

import argparse
import json
import logging
import queue
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import BaseModel

from showme.bus import Bus, add_bus_options, bus_from_args, wait_alive, wait_for_signal
from showme.schema.keys import SESSION_COMMANDS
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
from showme.service.daemon.lease_keeper import LeaseKeeper
from showme.service.daemon.robot_remote import RemoteRobot
from showme.service.daemon.searches import MOVE_TIME_S, BackgroundSearches, SearchesFull
from showme.service.sessions.checks import MAX_PAYLOAD_BYTES
from showme.service.sessions.engine import TEACHER_GRACE_S, SessionEngine
from showme.service.sessions.games import RegisteredGames
from showme.service.sessions.games_hosted import SearchPending
from showme.service.sessions.ports import RandomSessionIds
from showme.service.sessions.questions import BOARD_GAMES
from showme.service.sessions.writers import DaemonLease
from showme.service.store import EventStore, LeaseHeldError, open_store, resolve_db_url
from showme.service.store.engine import SCRATCH

log = logging.getLogger("dialogd")
DEFAULT_LISTEN = "tcp/127.0.0.1:7447"
ROBOT_AT_BOOT_S = 5.0
"""How long a restarted dialogd waits for robotd before it takes up sessions on the board."""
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
    """The session engine behind Zenoh. Zenoh delivers queries on its own threads; they
    are weighed and counted in there (`admission.py`) and queued, and one worker applies
    them in order, so the engine has one writer and robot requests are never made from
    inside a Zenoh callback. The robot's move searches run in worker processes
    (`searches.py`): a learner waits for its move, every other learner goes on."""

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
        self._apply(Parked(query, message, caller))
        if steps is not None and len(steps) > before:
            steps[-1]["receive_ms"] = (time.perf_counter() - arrived) * 1e3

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


def bootstrap(
    bus: Bus,
    store: EventStore,
    no_robot: bool,
    teacher_grace_s: float = TEACHER_GRACE_S,
    games: RegisteredGames | None = None,
    move_time_s: float = MOVE_TIME_S,
) -> Dialogd:
    """Wire everything, take up unfinished sessions, then open for business (queryables
    and the liveliness token last, so a teacher that sees dialogd finds its question)."""
    lease = DaemonLease(store)
    lease.renew()  # one dialogd per store: a second one stops here, in one line
    robot = None if no_robot else RemoteRobot(bus)
    searches = BackgroundSearches(lambda learner: daemon.move_found(learner), move_time_s)
    engine = SessionEngine(
        store,
        robot=robot,
        publisher=BusPublisher(bus),
        clock=time.perf_counter,
        ids=RandomSessionIds(),
        holder=lease.holder,
        teacher_grace_s=teacher_grace_s,
        games=games or RegisteredGames(),
        moves=searches,
    )
    daemon = Dialogd(bus, engine, lease, searches)
    if robot is not None:
        alive_key = bus.keys.alive("robotd")
        waits = any(r.status != "finished" and r.game in BOARD_GAMES for r in store.sessions())
        engine.robot_alive = wait_alive(bus, alive_key, ROBOT_AT_BOOT_S if waits else 1.0)
        if not engine.robot_alive:
            log.warning(
                "no robot present on %s: sessions on the board wait for robotd; "
                "start robotd, or restart dialogd with --no-robot",
                alive_key,
            )

        def robot_token(key: str, up: bool) -> None:
            log.info("liveliness: %s %s", key, "up" if up else "gone")
            daemon.inbox.put(("robot", up))

        bus.watch_alive(alive_key, robot_token)
    bus.watch_alive(
        bus.keys.teachers_alive(), lambda key, up: daemon.inbox.put(("teacher", (key, up)))
    )
    engine.load_unfinished()
    for command in SESSION_COMMANDS:
        bus.serve_raw(bus.keys.dialogd_served(command), daemon.on_query)
    bus.declare_alive(bus.keys.alive("dialogd"))
    return daemon


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="dialogd", description="the showme dialog service")
    add_bus_options(parser)
    parser.add_argument(
        "--db",
        default=None,
        help="a SQLAlchemy URL or SQLite path (default: $SHOWME_DB, then showme.db in the user "
        "data directory); memory: is a scratch SQLite file that is deleted on exit",
    )
    parser.add_argument(
        "--synchronous",
        choices=("full", "normal"),
        default="full",
        help="SQLite durability: full (default) survives a power cut; normal is faster and "
        "survives a crashed process but may lose the last commits on a power cut",
    )
    parser.add_argument(
        "--teacher-grace",
        type=float,
        default=TEACHER_GRACE_S,
        help="seconds a session waits for a teacher whose client vanished before it pauses "
        f"(default {TEACHER_GRACE_S:g}); it goes on when the teacher comes back",
    )
    parser.add_argument(
        "--turn-profile",
        type=Path,
        help="write the time of each step of every answered turn (receive, observe, decide, "
        "commit, next question, publish) to this JSON file on exit (showme bench turn)",
    )
    parser.add_argument(
        "--games-dir",
        type=Path,
        action="append",
        default=[],
        metavar="DIR",
        help="a folder of game files a StartSession may name: DIR/NAME.toml (or .json) is "
        "the game NAME; repeatable. Over the wire a game is named, never a path: without "
        "this only the shipped games (showme games) are taken",
    )
    parser.add_argument(
        "--move-time",
        type=float,
        default=MOVE_TIME_S,
        metavar="S",
        help="seconds the robot may think over one move of a hosted game (default "
        f"{MOVE_TIME_S:g}): its search stops at the deepest depth finished by then, and the "
        "move records that depth (replay searches as deep). Other learners are served "
        "meanwhile; the learner's own commands are refused as busy",
    )
    parser.add_argument(
        "--no-robot",
        action="store_true",
        help="run without robotd: demonstrations are taken as the teacher states them and "
        "visual questions go out as boards, without a picture",
    )
    args = parser.parse_args(argv)
    for folder in args.games_dir:
        if not folder.is_dir():
            print(f"dialogd: --games-dir {folder}: no such folder", file=sys.stderr)
            return 2
    logging.basicConfig(level=logging.INFO, format="dialogd: %(message)s", stream=sys.stderr)
    logging.getLogger("alembic").setLevel(logging.WARNING)  # migrations speak only when wrong
    bus = bus_from_args(args, DEFAULT_LISTEN, who="dialogd")  # a bad --config: one line
    scratch = tempfile.TemporaryDirectory(prefix="dialogd-") if args.db == SCRATCH else None
    url = f"sqlite:///{scratch.name}/events.db" if scratch else resolve_db_url(args.db)
    store = open_store(url, synchronous="NORMAL" if args.synchronous == "normal" else "FULL")
    stop = threading.Event()
    daemon: Dialogd | None = None
    keeper: LeaseKeeper | None = None
    try:
        games = RegisteredGames(tuple(d.resolve() for d in args.games_dir))
        daemon = bootstrap(bus, store, args.no_robot, args.teacher_grace, games, args.move_time)
        if args.turn_profile:
            daemon.engine.turn_steps = []
        keeper = LeaseKeeper(daemon.lease, _losing(daemon, stop))
        keeper.start()
        worker = threading.Thread(target=daemon.run, args=(stop,), daemon=True)
        worker.start()
        log.info("ready (store %s, %s)", url, "no robot" if args.no_robot else "robotd")
        wait_for_signal(stop)
        stop.set()
        if daemon.lost is not None:
            bus.close()  # the queryables and the token go first: nobody waits on us
        worker.join(timeout=5)
    except LeaseHeldError as error:
        print(f"dialogd: {error}", file=sys.stderr)
        return 2
    finally:
        if keeper is not None:
            keeper.stop()
        if daemon is not None:
            if daemon.searches is not None:
                daemon.searches.close()
            if daemon.lost is None:
                daemon.lease.release()
            if args.turn_profile and daemon.engine.turn_steps is not None:
                args.turn_profile.write_text(json.dumps(daemon.engine.turn_steps))
        bus.close()
        store.close()
        if scratch:
            scratch.cleanup()
    if daemon is not None and daemon.lost is not None:
        print(f"dialogd: stopped serving: {daemon.lost}", file=sys.stderr)
        return 1
    return 0


def _losing(daemon: Dialogd, stop: threading.Event) -> Callable[[str], None]:
    """What the lease keeper calls when another process holds the store: no command is
    applied from then on, and the main thread withdraws dialogd from the bus."""

    def lost(why: str) -> None:
        daemon.lose_lease(why)
        stop.set()

    return lost


if __name__ == "__main__":
    sys.exit(main())

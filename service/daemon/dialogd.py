"""dialogd: the session engine (`showme.service.sessions`) behind Zenoh.

`bootstrap` wires the store, the bus, the robot and the clock once; everything a command
does is the engine's, and how commands come and go is `serving.py`'s. The store lease is
renewed on its own thread (`lease_keeper.py`). A teacher may take as long as they like:
dialogd never times out a question, it just keeps it pending.
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Sequence
from pathlib import Path

from showme.bus import Bus, add_bus_options, bus_from_args, wait_alive, wait_for_signal
from showme.schema.keys import SESSION_COMMANDS
from showme.service.daemon.lease_keeper import LeaseKeeper
from showme.service.daemon.robot_remote import RemoteRobot
from showme.service.daemon.searches import MOVE_TIME_S, BackgroundSearches
from showme.service.daemon.serving import COMMAND_OF, LANES, BusPublisher, Dialogd
from showme.service.sessions.engine import TEACHER_GRACE_S, SessionEngine
from showme.service.sessions.games import RegisteredGames
from showme.service.sessions.ports import RandomSessionIds
from showme.service.sessions.questions import BOARD_GAMES
from showme.service.sessions.writers import DaemonLease
from showme.service.store import EventStore, LeaseHeldError, open_store, resolve_db_url
from showme.service.store.engine import SCRATCH

log = logging.getLogger("dialogd")
DEFAULT_LISTEN = "tcp/127.0.0.1:7447"
ROBOT_AT_BOOT_S = 5.0
"""How long a restarted dialogd waits for robotd before it takes up sessions on the board."""
__all__ = ["COMMAND_OF", "Dialogd", "bootstrap", "main"]


def bootstrap(
    bus: Bus,
    store: EventStore,
    no_robot: bool,
    teacher_grace_s: float = TEACHER_GRACE_S,
    games: RegisteredGames | None = None,
    move_time_s: float = MOVE_TIME_S,
    lanes: int = LANES,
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
    daemon = Dialogd(bus, engine, lease, searches, lanes)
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
            daemon.robot_token(up)

        bus.watch_alive(alive_key, robot_token)
    bus.watch_alive(bus.keys.teachers_alive(), daemon.teacher_token)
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
        "--lanes",
        type=int,
        default=LANES,
        metavar="N",
        help=f"worker threads that apply commands (default {LANES}): each learner's commands "
        "go to one of them, in order, so a learner's slow command holds up only the learners "
        "of its lane; 1 applies every command in turn",
    )
    parser.add_argument(
        "--no-robot",
        action="store_true",
        help="run without robotd: demonstrations are taken as the teacher states them and "
        "visual questions go out as boards, without a picture",
    )
    args = parser.parse_args(argv)
    if args.lanes < 1:
        print(f"dialogd: --lanes {args.lanes}: give 1 or more", file=sys.stderr)
        return 2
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
        daemon = bootstrap(
            bus, store, args.no_robot, args.teacher_grace, games, args.move_time, args.lanes
        )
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

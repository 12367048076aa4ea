"""The `showme` subcommands that speak over Zenoh: simteacher, teacher, router (router.py), and the
stack behind demo and teach."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

from showme.bus import (
    Bus,
    BusError,
    add_bus_options,
    bus_from_args,
    wait_alive,
)
from showme.clients.cli.router import add_router_command
from showme.clients.evaluation.result import SessionResult
from showme.clients.evaluation.sessions import PAPER_DEMONSTRATIONS
from showme.clients.presentation.session_report import print_session
from showme.clients.simulated.teacher import SimulatedTeacher, simulated_teacher
from showme.clients.teachers.dialogd_calls import (
    ATTEMPT_S,
    GIVE_UP_S,
    DialogdCalls,
    DialogdGone,
    IdentityRefused,
)
from showme.clients.teachers.link import Outcome, TeacherLink, session_events
from showme.schema.acts import TeacherAct
from showme.schema.game import builtin_games, game_path, game_spec
from showme.schema.ports import Teacher
from showme.schema.wire import AskQuestion, SessionParams, StartSession
from showme.service.knowledge.learner import replay
from showme.stack import running_stack, showme_cmd

DEFAULT_ENDPOINT = "tcp/127.0.0.1:7447"


class SpeakingOracle:
    """The simulated teacher of `showme simteacher` (sim or yes), which says what happens
    around it."""

    def __init__(self, oracle: SimulatedTeacher) -> None:
        self.oracle, self.kind = oracle, oracle.kind

    def answer(self, ask: AskQuestion) -> TeacherAct:
        return self.oracle.answer(ask)

    def notice(self, text: str) -> None:
        print(f"simteacher: {text}", file=sys.stderr, flush=True)


class LateTeacher:
    """The teacher of a session whose game is known once it is opened (a reattached one
    has its own): what is noticed before then is said on stderr."""

    def __init__(self, kind: str) -> None:
        self.kind = kind
        self.teacher: Teacher | None = None

    def answer(self, ask: AskQuestion) -> TeacherAct | None:
        assert self.teacher is not None, "a question before the session was opened"
        return self.teacher.answer(ask)

    def notice(self, text: str) -> None:
        if self.teacher is not None:
            self.teacher.notice(text)
        else:
            print(f"showme: {text}", file=sys.stderr, flush=True)


def teacher_options(p: argparse.ArgumentParser) -> None:
    add_bus_options(p)
    p.add_argument("--learner", help="whose knowledge is being taught (default: learner)")
    p.add_argument("--session", help="reattach to this session instead of starting one")
    p.add_argument(
        "--resume", action="store_true", help="go on with the learner's unfinished session"
    )
    p.add_argument("--wait", type=float, default=30.0, help="seconds to wait for dialogd to appear")
    p.add_argument(
        "--wait-robot", type=float, default=0.0, help="seconds to wait for robotd before starting"
    )
    p.add_argument(
        "--timeout",
        type=float,
        default=ATTEMPT_S,
        help=f"seconds to wait for each reply of dialogd before asking again "
        f"(default {ATTEMPT_S:g})",
    )
    p.add_argument(
        "--give-up",
        type=float,
        default=GIVE_UP_S,
        help="seconds without a reply from dialogd (gone, or stalled) before this teacher "
        f"stops with one line; the session waits in dialogd's store (default {GIVE_UP_S:g})",
    )


def dialogd_missing(args: argparse.Namespace, what: str) -> str:
    """The line a person reads when dialogd is not there: what to start, not the key of a
    request nobody heard."""
    where = ", ".join(args.connect or [DEFAULT_ENDPOINT])
    return (
        f"showme: dialogd at {where} is {what}: start it with `dialogd --listen {where}`, "
        "or leave --connect out and `showme teach` starts its own"
    )


def wire_name(game: str) -> str:
    """How a game is named over the wire: a shipped game by its name, a file of your own
    by its file name without the suffix (dialogd finds it in its --games-dir)."""
    return game if game in builtin_games() else Path(game).stem


def start_request(args: argparse.Namespace, teacher: str) -> StartSession | None:
    if args.session or args.resume:
        return None
    params = SessionParams(
        p_u=args.pu, max_turns=getattr(args, "max_turns", None), noise=getattr(args, "noise", 0.0)
    ).as_params()
    return StartSession(
        learner=args.learner or "learner",
        game=wire_name(args.game),
        policy=args.policy,
        seed=args.seed,
        params=params,
        teacher=teacher,
    )


def run_remote(args: argparse.Namespace, make_teacher: Any, kind: str) -> tuple[Bus, Outcome]:
    """Attach to dialogd, start or reattach the session, teach until it ends or pauses.
    The caller closes the bus it gets back (after reading the outcome's events)."""
    bus = bus_from_args(args, default_connect=DEFAULT_ENDPOINT)
    if not wait_alive(bus, bus.keys.alive("dialogd"), args.wait):
        bus.close()
        raise SystemExit(dialogd_missing(args, f"not running (waited {args.wait:g} s for it)"))
    if args.wait_robot and not wait_alive(bus, bus.keys.alive("robotd"), args.wait_robot):
        print("showme: no robotd yet; dialogd will pause until it comes", file=sys.stderr)
    teacher = LateTeacher(kind)
    calls = DialogdCalls(bus, teacher.notice, attempt_s=args.timeout, give_up_s=args.give_up)
    link = TeacherLink(bus, teacher, calls=calls)
    try:
        info = link.open(start_request(args, kind), args.session, args.learner or "learner")
        teacher.teacher = make_teacher(info.game, resume_command(args, info.session_id))
        return bus, link.run()
    except DialogdGone as error:
        bus.close()
        raise SystemExit(f"showme: {error}{_go_on(args, link)}") from None
    except (BusError, IdentityRefused) as error:  # refused: dialogd's line, or the router's
        bus.close()
        raise SystemExit(f"showme: {error}") from None
    except BaseException:
        bus.close()
        raise


def resume_command(args: argparse.Namespace, session_id: str) -> str:
    """The command that takes a paused session up again from where this one runs: `showme
    teach` stops the dialogd it started, so its session resumes with another `showme teach`
    on the same store; a session on a dialogd of one's own, with `showme teacher`."""
    kind = getattr(args, "teacher", "sim")
    if getattr(args, "own_stack", False):
        words = ["showme teach", f"--teacher {kind}", f"--session {session_id}"]
        words += [f"--db {args.db}"] if args.db else []
        words += ["--symbolic"] if args.symbolic else []
        return " ".join(words)
    command = "showme teacher" if kind == "terminal" else f"showme simteacher --teacher {kind}"
    words = [command, f"--session {session_id}"]
    words += [f"--connect {where}" for where in args.connect or []]
    words += [f"--config {args.config}"] if args.config else []
    words += [f"--prefix {args.prefix}"] if getattr(args, "prefix", None) else []
    words += [f"--identity {args.identity}"] if getattr(args, "identity", None) else []
    return " ".join(words)


def _go_on(args: argparse.Namespace, link: TeacherLink) -> str:
    """How to take the session up again once dialogd is back (it keeps what it committed)."""
    sid = link.info.session_id
    if not sid:
        return ""
    return f"; the session waits in its store: go on with {resume_command(args, sid)}"


def finish(bus: Bus, outcome: Outcome, as_json: bool, timings: str | None, resume: str) -> int:
    try:
        if outcome.status != "finished":
            print(f"session {outcome.session_id} paused: resume it with {resume}", file=sys.stderr)
            return 0
        events = session_events(bus, outcome.learner)
    except DialogdGone as error:
        raise SystemExit(f"showme: the session ended; its events were not read: {error}") from None
    finally:
        bus.close()
    if timings:
        with open(timings, "w") as out:
            json.dump(outcome.round_trips, out)
    mine = [e for e in events if e.session_id == outcome.session_id]
    print_session(SessionResult(state=replay(events), events=mine), as_json)
    return 0


def cmd_simteacher(args: argparse.Namespace) -> int:
    script = PAPER_DEMONSTRATIONS if args.script == "paper" else ()
    kind = getattr(args, "teacher", "sim")
    bus, outcome = run_remote(
        args,
        lambda game, _: SpeakingOracle(
            simulated_teacher(kind, game_spec(game), args.seed, args.noise, script)
        ),
        kind,
    )
    return finish(bus, outcome, args.json, args.timings, resume_command(args, outcome.session_id))


def cmd_teacher(args: argparse.Namespace) -> int:
    from showme.clients.teachers.terminal import TerminalTeacher

    bus, outcome = run_remote(
        args, lambda game, resume: TerminalTeacher(game, args.images, resume), "terminal"
    )
    return finish(bus, outcome, args.json, None, resume_command(args, outcome.session_id))


def now() -> float:
    return time.perf_counter()


def add_wire_commands(sub: Any, session_options: Any, policy_type: Any) -> Any:
    """The commands that talk over Zenoh; returns the `bench` subcommands, to add to."""
    sim = sub.add_parser("simteacher", help="the simulated teacher, over Zenoh")
    session_options(sim)
    teacher_options(sim)
    sim.add_argument(
        "--policy", type=policy_type, default="best", help="how the robot picks its questions"
    )
    sim.add_argument("--script", choices=("paper",), help="the paper's demonstrations")
    sim.add_argument(
        "--teacher",
        choices=("sim", "yes"),
        default="sim",
        help="yes: demonstrate like sim, say yes to every yes/no question",
    )
    sim.add_argument("--timings", help="write the turn round trips (ms) to this JSON file")
    sim.set_defaults(run=cmd_simteacher)
    person = sub.add_parser("teacher", help="teach in this terminal, over Zenoh")
    session_options(person)
    teacher_options(person)
    person.add_argument(
        "--policy", type=policy_type, default="best", help="how the robot picks its questions"
    )
    person.add_argument("--images", help="folder for the pictures of visual questions")
    person.set_defaults(run=cmd_teacher)
    add_router_command(sub, add_bus_options)
    bench = sub.add_parser(
        "bench", help="benchmarks that produce the figures of docs/performance.md"
    )
    benches = bench.add_subparsers(dest="bench_command", required=True)
    turn = benches.add_parser("turn", help="turn round trips over Zenoh, and the demo's wall time")
    turn.add_argument("--json", action="store_true", help="print one JSON object")
    turn.add_argument(
        "--sessions", type=int, default=12, help="plain sessions, the floor between them (12)"
    )
    turn.add_argument(
        "--visual-sessions", type=int, default=3, help="sessions of visual questions (3)"
    )
    turn.add_argument(
        "--demo", action="store_true", help="also time showme demo as a user runs it (demo_s)"
    )
    turn.add_argument("--symbolic", action="store_true", help="robotd without the simulation")
    turn.add_argument(
        "--policy",
        type=policy_type,
        default="best",
        help="the policy of the plain (not visual) sessions: its decide step is in "
        "steps_ms_median_no_robot (default best)",
    )
    turn.set_defaults(run=cmd_bench)
    memory = benches.add_parser(
        "memory", help="dialogd's RSS after 100 and after N sessions through it"
    )
    memory.add_argument("--sessions", type=int, default=1000, help="sessions to run (1000)")
    memory.add_argument("--json", action="store_true", help="print one JSON object")
    memory.set_defaults(run=cmd_bench_memory)
    load = benches.add_parser(
        "load", help="N simulated teachers at once, each a process, on one dialogd"
    )
    load.add_argument("--teachers", type=int, default=100, help="teachers at once (100)")
    load.add_argument(
        "--robot",
        choices=("none", "symbolic", "pybullet"),
        default="none",
        help="none (dialogd --no-robot, the default), or robotd beside dialogd, without or "
        "with the simulation: the teachers then share its one board",
    )
    load.add_argument(
        "--mode",
        choices=("client", "peer"),
        default="client",
        help="the teachers' Zenoh mode: client (the default of every client) or peer",
    )
    load.add_argument(
        "--lanes",
        type=int,
        default=None,
        metavar="N",
        help="dialogd's --lanes (default: dialogd's own); 1 applies every command in turn",
    )
    load.add_argument("--json", action="store_true", help="print one JSON object")
    load.set_defaults(run=cmd_bench_load)
    study = benches.add_parser(
        "study",
        help="N simulated participants through one showme study serve, and the access table",
    )
    study.add_argument("--participants", type=int, default=100, help="WebSocket clients (100)")
    study.add_argument(
        "--think-ms", type=float, default=50.0, help="each answer this long after its question"
    )
    study.add_argument(
        "--browsers", type=int, default=5, help="real Chromium participants beside them (5)"
    )
    study.add_argument("--json", action="store_true", help="print one JSON object")
    study.set_defaults(run=cmd_bench_study)
    return benches


def cmd_bench_study(args: argparse.Namespace) -> int:
    from showme.clients.bench.study import bench_study

    return bench_study(args.participants, args.think_ms, args.browsers, args.json)


def cmd_bench_load(args: argparse.Namespace) -> int:
    from showme.clients.bench.load import bench_load

    return bench_load(args.teachers, args.robot, args.mode, args.json, args.lanes)


def cmd_bench_memory(args: argparse.Namespace) -> int:
    from showme.clients.bench.memory import bench_memory

    return bench_memory(args.sessions, args.json)


def cmd_bench(args: argparse.Namespace) -> int:
    from showme.clients.bench.turn import bench_turn

    if args.sessions < 1 or args.visual_sessions < 0:
        print("showme bench turn: --sessions must be 1 or more, --visual-sessions 0 or more",
              file=sys.stderr)  # fmt: skip
        return 2
    return int(
        bench_turn(
            args.json, args.sessions, args.symbolic, args.policy, args.visual_sessions, args.demo
        )
    )


def demo_through_stack(as_json: bool, p_u: float, symbolic: bool = False) -> int:
    """The paper's example across three processes: dialogd, robotd, the simulated teacher."""
    robotd_args = ["--symbolic"] if symbolic else []
    with running_stack(dialogd_args=["--db", "memory:"], robotd_args=robotd_args) as stack:
        teacher = stack.spawn(
            showme_cmd(
                "simteacher",
                "--connect",
                stack.endpoint,
                "--learner",
                "demo",
                "--game",
                "connect4",
                "--policy",
                "scripted",
                "--seed",
                "0",
                "--script",
                "paper",
                "--pu",
                str(p_u),
                "--wait-robot",
                "60",
                *(["--json"] if as_json else []),
            ),
            quiet=False,
        )
        return teacher.wait()


def _games_dir(args: Any) -> list[str]:
    """A game file of your own, for the dialogd this command starts: dialogd takes games
    by name only (`service/sessions/games.py`), so its folder is registered and the game
    sent by its name (`wire_name`)."""
    if args.game in builtin_games():
        return []
    path = game_path(args.game)  # a missing file is refused here, in one line
    if path.stem in builtin_games():
        raise SystemExit(
            f"showme: {path}: a game file named like a shipped game ({path.stem}); rename it"
        )
    return ["--games-dir", str(path.parent.resolve())]


def teach_through_stack(args: Any) -> int:
    """`showme teach`: attach with --connect, or start dialogd and robotd first."""
    from showme.service.store import resolve_db_url

    command = cmd_teacher if args.teacher == "terminal" else cmd_simteacher
    args.timings = None
    if args.connect or args.config:
        return command(args)
    dialogd_args = ["--db", resolve_db_url(args.db), *_games_dir(args)]
    robotd_args = ["--symbolic"] if args.symbolic else []
    with running_stack(dialogd_args=dialogd_args, robotd_args=robotd_args) as stack:
        args.connect, args.wait_robot = [stack.endpoint], max(args.wait_robot, 60.0)
        args.own_stack = True
        return command(args)

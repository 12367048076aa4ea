"""What `showme play` and `showme bench play` do, imported only when they run, so the
other commands start no slower for them."""

from __future__ import annotations

import argparse
import contextlib
import json

from rich.console import Console
from rich.progress import Progress
from rich.table import Table

from showme.clients.cli.play_commands import OPPONENTS, PlayError
from showme.clients.simulated.games import RecordedPlay
from showme.clients.simulated.match import MatchResult
from showme.clients.simulated.measure import knowledge_report
from showme.clients.simulated.reference import reference_player
from showme.clients.simulated.sessions import PAPER_DEMONSTRATIONS, run_session
from showme.schema.game import GameSpec, game_spec
from showme.service.knowledge.learner import LearnerState
from showme.service.play.learned import learned_predicate
from showme.service.play.players import Player, RandomPlayer, SearchPlayer
from showme.service.play.position import MoveRules
from showme.service.sessions.learners import load_learner
from showme.service.sessions.writers import LearnerLease
from showme.service.store import EventStore
from showme.service.store.memory import InMemoryEventStore


def _checked(state: LearnerState, name: str, game: str) -> LearnerState:
    if not state.game:
        raise PlayError(f"no learner {name!r} in the store")
    if state.game != game:
        raise PlayError(f"learner {name!r} learned {state.game}, not {game}")
    return state


def stored_learner(name: str, game: str, db: str | None) -> LearnerState:
    """The learner's state, folded from its events in the store."""
    from showme.service.store import open_store, resolve_db_url

    store = open_store(resolve_db_url(db))
    try:
        return _checked(load_learner(store, name), name, game)
    finally:
        store.close()


def robot_store(args: argparse.Namespace) -> tuple[EventStore, str]:
    """Where the robot's learner lives, and its name: the store for `--learner`, or an
    in-memory store holding a learner taught here first. `scripted` is the paper's
    dialog (section 4.3): its demonstrations are Connect Four's."""
    if args.learner:
        from showme.service.store import open_store, resolve_db_url

        store = open_store(resolve_db_url(args.db))
        try:
            _checked(load_learner(store, args.learner), args.learner, args.game)
        except PlayError:
            store.close()
            raise
        return store, args.learner
    if args.policy == "scripted" and args.game != "connect4":
        raise PlayError("the scripted policy is the paper's Connect Four dialog")
    script = PAPER_DEMONSTRATIONS if args.policy == "scripted" else ()
    memory = InMemoryEventStore()
    run_session(args.game, args.policy, args.seed, script=script, store=memory, learner="robot")
    return memory, "robot"


def opponent_for(args: argparse.Namespace, spec: GameSpec, rules: MoveRules) -> Player:
    kind: str = args.opponent
    if kind == "random":
        return RandomPlayer("random", rules)
    if kind == "reference":
        return reference_player(spec, args.depth)
    if kind.startswith("learner:") and kind != "learner:":
        name = kind.split(":", 1)[1]
        state = stored_learner(name, spec.name, args.db)
        return SearchPlayer.of(name, rules, learned_predicate(state, rules), args.depth)
    raise PlayError(f"unknown opponent {kind!r}: choose one of {', '.join(OPPONENTS)}")


def play(args: argparse.Namespace) -> int:
    if args.robot and args.game != "connect4":
        raise PlayError("--robot plays Connect Four: it is the board on robotd's table")
    if args.games < 1 or args.depth < 1:
        raise PlayError("--games and --depth must be at least 1")
    if args.learner is None and args.policy is None:
        raise PlayError("say whose knowledge plays: --learner NAME, or --policy P to teach one")
    spec = game_spec(args.game)
    if args.opponent == "terminal":
        from showme.clients.cli.play_hosted import play_hosted

        return play_hosted(args, spec)
    if args.connect or args.config:
        raise PlayError("--connect hosts a game in dialogd for a person: --opponent terminal")
    rules = MoveRules(spec)
    opponent = opponent_for(args, spec, rules)
    store, name = robot_store(args)
    with contextlib.ExitStack() as held:
        held.callback(store.close)
        recorded = RecordedPlay(
            store, name, spec, args.opponent, opponent, args.depth, args.seed, learn=args.learn
        )
        if args.learner:
            recorded.lease = held.enter_context(LearnerLease(store, name))
        if args.robot:
            return _at_the_robot(recorded, args, store, name)
        with Progress(disable=args.json, transient=True) as progress:
            task = progress.add_task(f"{spec.name}: robot v {args.opponent}", total=args.games)
            result = recorded.play(args.games, progress=lambda: progress.advance(task))
        state = load_learner(store, name)
    if args.json:
        print(json.dumps(recorded.summary(result)))
        return 0
    print_match(result, state, args)
    return 0


COLUMNS = ("games", "wins", "draws", "losses", "score", "illegal_moves", "move_ms_median")
SAID = {"robot": "the robot won", "opponent": "the opponent won", "draw": "a draw"}


def _at_the_robot(
    recorded: RecordedPlay, args: argparse.Namespace, store: EventStore, name: str
) -> int:
    """The games on robotd's board: robotd (PyBullet Baxter, camera) as its own process."""
    from showme.bus import Bus, wait_alive, zenoh_config
    from showme.clients.teachers.robot_table import BoardMismatch, RobotTable
    from showme.service.daemon.robot_remote import RemoteRobot
    from showme.stack import running_stack

    with running_stack(dialogd_args=["--db", "memory:"]) as stack:
        bus = Bus.open(zenoh_config(connect=[stack.endpoint]))
        try:
            if not wait_alive(bus, bus.keys.alive("robotd"), 120):
                raise PlayError("robotd did not come up")
            recorded.board_side = RobotTable(RemoteRobot(bus), MoveRules(recorded.spec))
            try:
                result = recorded.play(args.games)
            except BoardMismatch as error:
                raise PlayError(f"the game stopped: {error}") from error
        finally:
            bus.close()
    if args.json:
        print(json.dumps(recorded.summary(result)))
    else:
        print_match(result, load_learner(store, name), args)
    return 0


def print_match(result: MatchResult, state: LearnerState, args: argparse.Namespace) -> None:
    summary = result.as_json()
    report = knowledge_report(state)
    if len(result.records) <= 10:
        for number, record in enumerate(result.records, 1):
            first = "the robot" if record.robot_first else "the opponent"
            said = "".join(
                f"; the robot said it had won, and the teacher {'agreed' if c else 'said no'}"
                for c in record.claims
            )
            print(f"game {number} ({first} first): {SAID[record.result]}{said}")
            print("  moves: " + " ".join(str(m) for m in record.moves))
    table = Table(title=f"{summary['game']}: robot v {args.opponent}, depth {args.depth}")
    for column in COLUMNS:
        table.add_column(column, justify="right")
    table.add_row(
        *(
            f"{summary[c]:.3f}" if isinstance(summary[c], float) else str(summary[c])
            for c in COLUMNS
        )
    )
    Console().print(table)
    claims = [c for r in result.records for c in r.claims]
    unseen = sum(r.unseen_loss for r in result.records)
    print(
        f"knowledge: coverage {report['coverage']:.3f}, precision {report['precision']:.3f}; "
        f"claimed wins {len(claims)} ({claims.count(False)} denied); "
        f"losses the robot did not see coming {unseen}"
    )


def bench(args: argparse.Namespace) -> int:
    from showme.clients.bench.play import bench_play

    if args.max_depth < 1 or args.positions < 1:
        raise PlayError("--max-depth and --positions must be at least 1")
    figures = bench_play(args.game, args.max_depth, args.positions, args.seed)
    if args.json:
        print(json.dumps(figures))
        return 0
    table = Table(title=f"{figures['game']}: search on {figures['positions']} positions")
    columns = ("depth", "move_ms_median", "move_ms_max", "nodes_per_move_mean", "nodes_per_s")
    for column in columns:
        table.add_column(column, justify="right")
    for row in figures["depths"]:
        table.add_row(
            *(f"{row[c]:.1f}" if isinstance(row[c], float) else str(row[c]) for c in columns)
        )
    Console().print(table)
    return 0

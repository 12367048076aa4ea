"""`showme play --opponent terminal`: a person plays the robot through the session engine,
which hosts the game (`service/sessions/games_hosted.py`): in this process on `--db`, or
in dialogd over Zenoh with `--connect ENDPOINT`. The person judges: the robot's claims of
a win are confirmed or denied at the keyboard, and with `--learn` the game's lesson is one
session of the `play` policy with the person as teacher (the terminal teacher).
"""

from __future__ import annotations

import argparse
import contextlib
import json
from collections.abc import Callable

from pydantic import BaseModel

from showme.clients.cli.play_commands import PlayError
from showme.clients.evaluation.sessions import local_engine, run_session
from showme.clients.referee.match import MatchResult
from showme.clients.referee.referee import GameRecord
from showme.clients.teachers.game_link import GameLeft, Send, bus_sender, play_one
from showme.clients.teachers.terminal import TerminalTeacher
from showme.clients.teachers.terminal_player import TerminalPlayer, typed_as_one_number
from showme.schema.game import GameSpec
from showme.schema.wire import GameView, StartGame, StartSession
from showme.service.knowledge.learner import LearnerState, replay
from showme.service.play.decide import move_of
from showme.service.play.position import MoveRules
from showme.service.sessions.learners import load_learner
from showme.service.sessions.ports import CountingSessionIds
from showme.service.sessions.writers import LearnerLease

SAID = {"robot": "the robot won", "opponent": "you won", "draw": "a draw"}


def record_of(rules: MoveRules, view: GameView) -> GameRecord:
    """A hosted game's end as `showme play` reports every game."""
    return GameRecord(
        robot_first=view.robot_player == rules.player_ids[0],
        moves=[rules.label(move_of(rules, m)) for m in view.moves],
        result=view.result or "draw",
        claims=[m.claim for m in view.moves if m.by == "robot" and m.claim is not None],
        reason=view.reason,
        lesson=view.lesson,
    )


def play_hosted(args: argparse.Namespace, spec: GameSpec) -> int:
    from showme.clients.cli.play_runs import print_match, robot_store

    rules = MoveRules(spec)
    if not typed_as_one_number(rules):
        raise PlayError(
            "--opponent terminal plays games whose move is a column or a cell (Connect Four,"
            " tic-tac-toe and their like), not a choice of pieces"
        )
    if args.robot:
        raise PlayError("--robot plays the simulated opponents; a person plays at the terminal")
    person = TerminalPlayer(rules)
    with contextlib.ExitStack() as held:
        if args.connect or args.config:
            if args.db or not args.learner:
                raise PlayError("--connect plays a learner of dialogd's store: --learner, no --db")
            from showme.clients.cli.wire_commands import wire_name

            name, game = args.learner, wire_name(args.game)  # dialogd takes games by name
            send, learn, state_now = _over_zenoh(args, held, game, person)
        else:
            store, name = robot_store(args)
            game = spec.name
            held.callback(store.close)
            lease = held.enter_context(LearnerLease(store, name)) if args.learner else None
            engine = local_engine(store, holder=lease.holder if lease else "")

            def send(message: BaseModel) -> BaseModel:
                if lease is not None:
                    lease.renew()  # a person may think for minutes between moves
                return engine.handle(message)

            def learn() -> None:
                before = load_learner(store, name)
                ids = CountingSessionIds(prefix=f"{name}.lesson-", count=before.sessions)
                holder = lease.holder if lease else ""
                teacher = TerminalTeacher(spec.name)
                run_session(spec.name, "play", args.seed, teacher=teacher, learner=name,
                            store=store, ids=ids, holder=holder)  # fmt: skip

            def state_now() -> LearnerState:
                return load_learner(store, name)

        start = StartGame(
            learner=name, game=game, depth=args.depth, seed=args.seed, opponent="terminal"
        )
        result = MatchResult(game=spec.name)
        for _ in range(args.games):
            try:
                view = play_one(send, person, start)
            except GameLeft:
                print("the game waits where you left it: the same command goes on with it")
                return 0
            except RuntimeError as error:
                raise PlayError(f"the game stopped: {error}") from error
            result.records.append(record_of(rules, view))
            person.show(person.position(view), f"{SAID[view.result or 'draw']}: {view.reason}")
            if args.learn and view.lesson is not None:
                learn()
        state = state_now()
    if args.json:
        print(json.dumps(result.as_json()))
    else:
        print_match(result, state, args)
    return 0


def _over_zenoh(
    args: argparse.Namespace, held: contextlib.ExitStack, game: str, person: TerminalPlayer
) -> tuple[Send, Callable[[], None], Callable[[], LearnerState]]:
    """`send` to dialogd, a learning turn through it and the learner's state as its stream
    has it; `game` is the game as dialogd names it (`wire_name`)."""
    from showme.bus import BusError, bus_from_args, wait_alive
    from showme.clients.cli.wire_commands import DEFAULT_ENDPOINT
    from showme.clients.teachers.dialogd_calls import DialogdGone
    from showme.clients.teachers.link import TeacherLink, session_events

    bus = bus_from_args(args, default_connect=DEFAULT_ENDPOINT)
    held.callback(bus.close)
    if not wait_alive(bus, bus.keys.alive("dialogd"), args.wait):
        raise PlayError(f"no dialogd answered within {args.wait:g} s")

    def learn() -> None:
        opening = StartSession(
            learner=args.learner, game=game, policy="play", seed=args.seed, teacher="terminal"
        )
        link = TeacherLink(bus, TerminalTeacher(args.game))
        try:
            link.open(opening, None, args.learner)
            link.run()
        except (DialogdGone, BusError) as error:
            raise PlayError(f"the learning turn stopped: {error}") from None

    def state_now() -> LearnerState:
        return replay(session_events(bus, args.learner))

    return bus_sender(bus, person.notice), learn, state_now

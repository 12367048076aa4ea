"""`showme play`: the robot plays what it learned, against random, reference, a person or
another learner, and `showme bench play`: how fast its search is.

The robot's knowledge comes from a learner in the event store (`--learner L [--db URL]`)
or from a fresh learner taught in this process by the simulated teacher first
(`--policy P --seed S`). Either way it is the fold of the learner's events. The work is in
`play_runs`, imported when a command runs.
"""

from __future__ import annotations

import argparse
from typing import Any

OPPONENTS = ("random", "reference", "terminal", "learner:NAME")


class PlayError(ValueError):
    """A play request that cannot be served: the message says why, in one line."""


def cmd_play(args: argparse.Namespace) -> int:
    from showme.clients.cli.play_runs import play

    return play(args)


def cmd_bench_play(args: argparse.Namespace) -> int:
    from showme.clients.cli.play_runs import bench

    return bench(args)


def register(sub: Any, game_type: Any, policy_type: Any) -> None:
    p = sub.add_parser(
        "play",
        help="the robot plays what it learned",
        description="The robot plays with its learned win predicate; every game is events "
        "in the learner's stream. Against --opponent terminal you judge its claims of a win "
        "(type '3 won' when your move wins); with --connect ENDPOINT the game is hosted by "
        "dialogd there, on a learner of dialogd's store.",
    )
    p.add_argument(
        "--game",
        type=game_type,
        default="connect4",
        help="a game's name (see showme games) or the path of a game file",
    )
    p.add_argument("--learner", help="a learner in the event store plays")
    p.add_argument("--db", help="the event store (default: $SHOWME_DB, then the user data dir)")
    p.add_argument(
        "--policy",
        type=policy_type,
        help="teach a fresh learner with this policy first (in this process, simulated teacher)",
    )
    p.add_argument("--opponent", default="reference", help=", ".join(OPPONENTS))
    p.add_argument("--games", type=int, default=10, help="games to play, colours alternating")
    p.add_argument("--depth", type=int, default=4, help="plies the search looks ahead")
    p.add_argument("--seed", type=int, default=0, help="seeds the teaching and the tie breaks")
    p.add_argument(
        "--robot",
        action="store_true",
        help="Connect Four at robotd's board: Baxter's arm, the teacher's hand, the camera",
    )
    p.add_argument(
        "--learn",
        action="store_true",
        help="after a denied claim or an unseen loss, one learning turn with the teacher "
        "(the simulated one, who judges by the true rules; with terminal, you)",
    )
    from showme.bus import add_bus_options

    add_bus_options(p)  # --connect ENDPOINT: dialogd hosts the game (--opponent terminal)
    p.add_argument("--wait", type=float, default=30.0, help="seconds to wait for dialogd")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=cmd_play)


def register_bench(bench_sub: Any, game_type: Any) -> None:
    p = bench_sub.add_parser("play", help="search speed by depth: move time and nodes per second")
    p.add_argument(
        "--game",
        type=game_type,
        default="connect4",
        help="a game's name (see showme games) or the path of a game file",
    )
    p.add_argument("--max-depth", type=int, default=8, help="deepest search measured")
    p.add_argument("--positions", type=int, default=20, help="positions from seeded random games")
    p.add_argument("--seed", type=int, default=1, help="seeds the random games")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=cmd_bench_play)

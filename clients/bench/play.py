"""`showme bench play`: the search's speed by depth, with full knowledge.

The positions are taken from seeded random games (every few plies, none already won), so
that the figure covers openings and middle games alike. For each depth: the median and
worst time of one move (the whole iterative deepening), and nodes searched per second.
"""

from __future__ import annotations

import statistics
import time
from typing import Any

from showme.clients.referee.reference import reference_predicate
from showme.schema.game import game_spec
from showme.service.knowledge.draws import SeededDraws
from showme.service.play.position import MoveRules, Position
from showme.service.play.search import Search


def sample_positions(rules: MoveRules, count: int, seed: int, every: int = 6) -> list[Position]:
    predicate = reference_predicate(rules.spec, rules)
    draws = SeededDraws("bench-play", seed)
    found: list[Position] = []
    while len(found) < count:
        pos = rules.initial()
        while len(found) < count:
            moves = rules.moves(pos)
            if not moves:
                break
            if pos.ply % every == 0:
                found.append(pos)
            move = moves[draws.below(len(moves))]
            mover = pos.to_move
            pos = rules.play(pos, move)
            if predicate.winner_after(pos, mover, move[0]) is not None:
                break
    return found


def bench_play(game: str, max_depth: int, positions: int, seed: int) -> dict[str, Any]:
    spec = game_spec(game)
    rules = MoveRules(spec)
    predicate = reference_predicate(spec, rules)
    sample = sample_positions(rules, positions, seed)
    rows = []
    for depth in range(1, max_depth + 1):
        search = Search(rules, predicate, depth)
        times: list[float] = []
        nodes = 0
        for index, pos in enumerate(sample):
            before = search.stats.nodes
            started = time.perf_counter()
            search.choose(pos, SeededDraws("bench-play", seed, index))
            times.append((time.perf_counter() - started) * 1e3)
            nodes += search.stats.nodes - before
        rows.append(
            {
                "depth": depth,
                "move_ms_median": statistics.median(times),
                "move_ms_max": max(times),
                "nodes_per_move_mean": nodes / len(sample),
                "nodes_per_s": nodes / (sum(times) / 1e3),
            }
        )
    return {"game": game, "positions": len(sample), "seed": seed, "depths": rows}

"""Iterative-deepening alpha-beta (negamax) with a transposition table and move ordering.

Why alpha-beta and not MCTS: the games here are small, deterministic and of perfect
information, and the robot's knowledge is a terminal test, not a playout policy. A
depth-limited alpha-beta sees every threat within its horizon exactly (what the tests of
"a robot that does not know the diagonals does not block them" need), it is reproducible
move for move, and at equal depth the learned and the reference player differ only in
their predicate. MCTS with random playouts would mix the predicate with playout noise.

Iterative deepening fills the transposition table with each depth's best moves, which
then order the next depth's search. Values are from the point of view of the player to
move; a win found with more depth left (sooner) is worth more.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Protocol

from showme.service.play.position import Move, MoveRules, Position
from showme.service.play.predicate import WinPredicate

WIN = 1_000_000
_EXACT, _LOWER, _UPPER = 0, 1, 2
_TABLE_LIMIT = 1 << 20
_CHECK_EVERY = 2048
"""Nodes searched between two looks at the time left (a look costs a clock read)."""
TimeUp = Callable[[], bool]
"""Whether the search must stop now: the edge passes a deadline, the pure core no clock."""


class _OutOfTime(Exception):
    """Unwinds a depth that time did not let finish."""


class Chooser(Protocol):
    """A seeded source of choices (the pure core never holds global random state)."""

    def below(self, n: int) -> int: ...


@dataclass
class SearchStats:
    nodes: int = 0
    depth: int = 0
    cut: bool = False
    """Time ran out before `Search.depth`: the move is the one `depth` plies deep."""


@dataclass
class Search:
    """One player's search: its move rules, its win predicate, its depth."""

    rules: MoveRules
    predicate: WinPredicate
    depth: int
    table: dict[object, tuple[int, int, int, Move | None]] = field(default_factory=dict)
    stats: SearchStats = field(default_factory=SearchStats)
    _time_up: TimeUp | None = field(default=None, init=False, repr=False)
    _next_look: int = field(default=0, init=False, repr=False)

    def __post_init__(self) -> None:
        self._weights = {p: self.predicate.cell_weights(p) for p in self.rules.player_ids}

    def _key(self, pos: Position) -> object:
        stacks = pos.stacks if self.rules.spec.stacking else pos.masks
        if self.predicate.ordered:
            return stacks, pos.to_move, pos.given, pos.placed
        return stacks, pos.to_move, pos.given

    def _ordered(self, pos: Position, moves: list[Move], first: Move | None) -> list[Move]:
        weights = self._weights[pos.to_move]
        moves = sorted(moves, key=lambda m: -weights[m[0]] if m[0] >= 0 else 0)
        if first is not None and first in moves:
            moves.remove(first)
            moves.insert(0, first)
        return moves

    def value(self, pos: Position, depth: int, alpha: int, beta: int) -> int:
        """Negamax value of `pos` for the player to move, searched `depth` plies deep."""
        self.stats.nodes += 1
        if self._time_up is not None and self.stats.nodes >= self._next_look:
            self._next_look = self.stats.nodes + _CHECK_EVERY
            if self._time_up():
                raise _OutOfTime()
        moves = self.rules.moves(pos)
        if not moves:
            return 0
        if depth == 0:
            return self.predicate.heuristic(pos, pos.to_move)
        key = self._key(pos)
        entry = self.table.get(key)
        first = None
        if entry is not None:
            stored_depth, stored, flag, first = entry
            if stored_depth >= depth:
                if flag == _EXACT:
                    return stored
                if flag == _LOWER and stored >= beta:
                    return stored
                if flag == _UPPER and stored <= alpha:
                    return stored
        start_alpha = alpha
        best, best_move = -WIN * 2, None
        for move in self._ordered(pos, moves, first):
            score = self._after(pos, move, depth, alpha, beta)
            if score > best:
                best, best_move = score, move
            alpha = max(alpha, score)
            if alpha >= beta:
                break
        flag = _UPPER if best <= start_alpha else _LOWER if best >= beta else _EXACT
        if len(self.table) < _TABLE_LIMIT:
            self.table[key] = (depth, best, flag, best_move)
        return best

    def _after(self, pos: Position, move: Move, depth: int, alpha: int, beta: int) -> int:
        """The value of playing `move` in `pos`, for the player who plays it."""
        child = self.rules.play(pos, move)
        winner = self.predicate.winner_after(child, pos.to_move, move[0])
        if winner is not None:
            self.stats.nodes += 1
            return WIN + depth if winner == pos.to_move else -(WIN + depth)
        return -self.value(child, depth - 1, -beta, -alpha)

    def root_values(self, pos: Position, depth: int) -> list[tuple[Move, int]]:
        """Every root move with a value exact enough to tell the best ones apart."""
        moves = self._ordered(pos, self.rules.moves(pos), self._best_stored(pos))
        found: list[tuple[Move, int]] = []
        best = -WIN * 2
        for move in moves:
            # A window just under the best so far: moves as good as it get exact values.
            score = self._after(pos, move, depth, best - 1, WIN * 2)
            found.append((move, score))
            best = max(best, score)
        return found

    def _best_stored(self, pos: Position) -> Move | None:
        entry = self.table.get(self._key(pos))
        return entry[3] if entry else None

    def choose(self, pos: Position, chooser: Chooser, time_up: TimeUp | None = None) -> Move:
        """The best move at full depth; ties broken by `chooser`, so that two equal players
        do not replay one game forever. When `time_up` says so before the full depth, the
        best move of the deepest depth finished (depth 1 always finishes), and
        `stats.cut`: `Search` at `stats.depth` chooses that very move again (replay)."""
        # A table kept from earlier moves would hold deeper values and so search deeper
        # than `depth`: two players at equal depth must see equally far.
        self.table.clear()
        self.stats.cut = False
        values: list[tuple[Move, int]] = []
        for depth in range(1, self.depth + 1):
            self._time_up, self._next_look = (time_up if values else None), 0
            try:
                found = self.root_values(pos, depth)
            except _OutOfTime:
                self.stats.cut = True
                break
            finally:
                self._time_up = None
            values = found
            self.stats.depth = depth
            if max(v for _, v in values) >= WIN:
                break
        best = max(v for _, v in values)
        ties: Sequence[Move] = sorted(m for m, v in values if v == best)
        return ties[chooser.below(len(ties))]

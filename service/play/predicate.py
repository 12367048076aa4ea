"""A win predicate compiled for search: which patterns win for which player, as bitmasks.

Both the learner's predicate (`learned`) and the reference player's (the true rules, with
the simulated teacher) are patterns of (cell, piece spec) pairs, the form the robot
already speaks (`*` for any value of a feature). Compiling them here into masks over a
`Position` is what lets one search serve both: the only difference between the robot and
the reference is which patterns go in, and the flags below that its beliefs set.

* `ordered`: the robot believes the order of placement matters, so a pattern wins only
  when its pieces were placed in the order of its cells (lowest, then leftmost, first).
A pattern may also forbid pieces: `~` before a code says the cell must not hold such a
piece (the learner's "exactly four" and "not closed by the other player", the true rules'
exact and blocked lines).

The heuristic at the search's horizon uses the same patterns: a line the robot does not
know is a line it neither builds nor fears.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

from showme.service.play.position import MoveRules, Position

SpecPattern = tuple[tuple[int, str], ...]
NOT = "~"
WILDCARD = "*"
#: Cells (a mask) whose top pieces must all have these feature-value keys.
Group = tuple[int, tuple[int, ...]]
#: (mask of the wanted cells, wanted groups, wanted cells in placement order, banned
#: groups: cells none of whose top pieces may have all of the group's keys)
Compiled = tuple[int, tuple[Group, ...], tuple[int, ...], tuple[Group, ...]]

#: Weight of an open pattern holding n matching pieces: three of four is worth far more
#: than three scattered ones.
_WEIGHT = tuple(0 if n == 0 else 1 << (3 * n) for n in range(17))


def _groups(rules: MoveRules, pieces: list[tuple[int, str]]) -> tuple[Group, ...]:
    groups: dict[tuple[int, ...], int] = {}
    for cell, code in pieces:
        keys = tuple(rules.key_of[(i, v)] for i, v in enumerate(code) if v != WILDCARD) or (
            rules.occupied_key,
        )
        groups[keys] = groups.get(keys, 0) | (1 << cell)
    return tuple((m, k) for k, m in sorted(groups.items()))


def compile_pattern(rules: MoveRules, pattern: SpecPattern) -> Compiled:
    wanted = [(cell, code) for cell, code in pattern if not code.startswith(NOT)]
    banned = [(cell, code[1:]) for cell, code in pattern if code.startswith(NOT)]
    mask = 0
    for cell, _ in wanted:
        mask |= 1 << cell
    cells = tuple(sorted(c for c, _ in wanted))
    return mask, _groups(rules, wanted), cells, _groups(rules, banned)


@dataclass(frozen=True)
class WinPredicate:
    rules: MoveRules
    #: Compiled patterns that win for each player id.
    patterns: Mapping[int, tuple[Compiled, ...]]
    ordered: bool = False
    _through: dict[tuple[int, int], tuple[Compiled, ...]] = field(
        default_factory=dict, compare=False, repr=False
    )

    _simple: dict[int, tuple[tuple[int, tuple[int, ...]], ...]] = field(
        default_factory=dict, compare=False, repr=False
    )
    _general: dict[int, tuple[Compiled, ...]] = field(
        default_factory=dict, compare=False, repr=False
    )

    def __post_init__(self) -> None:
        for player, compiled in self.patterns.items():
            # Patterns that ask one feature value of every cell (Connect Four's lines) are
            # scored by a fast path at the horizon, grouped by that value.
            simple: dict[int, list[int]] = {}
            general = []
            for pattern in compiled:
                groups = pattern[1]
                if len(groups) == 1 and len(groups[0][1]) == 1 and not pattern[3]:
                    simple.setdefault(groups[0][1][0], []).append(pattern[0])
                else:
                    general.append(pattern)
            self._simple[player] = tuple((k, tuple(m)) for k, m in sorted(simple.items()))
            self._general[player] = tuple(general)
            for cell in range(self.rules.cells):
                bit = 1 << cell
                self._through[(player, cell)] = tuple(p for p in compiled if p[0] & bit)

    @classmethod
    def of(
        cls,
        rules: MoveRules,
        patterns: Mapping[int, Iterable[SpecPattern]],
        *,
        ordered: bool = False,
    ) -> WinPredicate:
        compiled = {
            player: tuple(compile_pattern(rules, p) for p in sorted(set(found)))
            for player, found in patterns.items()
        }
        return cls(rules=rules, patterns=compiled, ordered=ordered)

    def _shows(self, pos: Position, pattern: Compiled) -> bool:
        masks = pos.masks
        for group, keys in pattern[1]:
            for key in keys:
                if masks[key] & group != group:
                    return False
        for group, keys in pattern[3]:
            having = group
            for key in keys:
                having &= masks[key]
            if having:
                return False
        if self.ordered:
            placed = pos.placed
            cells = pattern[2]
            return all(placed[a] < placed[b] for a, b in itertools.pairwise(cells))
        return True

    def completed(self, pos: Position, player: int, cell: int) -> bool:
        """A pattern of `player` through `cell` shows: the move there completed a win."""
        return any(self._shows(pos, p) for p in self._through.get((player, cell), ()))

    def completed_cells(self, pos: Position, player: int, cell: int) -> tuple[int, ...] | None:
        """The cells of a pattern of `player` that the move at `cell` completed, if any."""
        if cell < 0:
            return None
        for pattern in self._through.get((player, cell), ()):
            if self._shows(pos, pattern):
                return pattern[2]
        return None

    def winner_after(self, pos: Position, mover: int, cell: int) -> int | None:
        """Who this predicate says has won, just after `mover` played at `cell`: the mover,
        when a pattern of theirs through that cell now shows."""
        if cell >= 0 and self.completed(pos, mover, cell):
            return mover
        return None

    def heuristic(self, pos: Position, player: int) -> int:
        """Open patterns of `player` minus the other's, weighted by how full they are."""
        return self._open(pos, player) - self._open(pos, self.rules.other(player))

    def _open(self, pos: Position, player: int) -> int:
        masks = pos.masks
        occupied = masks[self.rules.occupied_key]
        total = 0
        for key, simple in self._simple.get(player, ()):
            fits = masks[key]
            spoilt = occupied & ~fits
            for mask in simple:
                if mask & spoilt == 0:
                    total += _WEIGHT[(mask & fits).bit_count()]
        for mask, groups, _, _ in self._general.get(player, ()):
            filled = occupied & mask
            if not filled:
                continue
            fitting = 0
            for group, keys in groups:
                fit = group
                for key in keys:
                    fit &= masks[key]
                fitting |= fit
            if filled == fitting:
                total += _WEIGHT[fitting.bit_count()]
        return total

    def cell_weights(self, player: int) -> tuple[int, ...]:
        """How many of `player`'s patterns pass through each cell: the move order's guide,
        which in Connect Four is centre first."""
        return tuple(len(self._through.get((player, c), ())) for c in range(self.rules.cells))

"""A rule's extension: the closure of its base under the transformations it believes.

Closure is iterated to a fixpoint and every member keeps its own pivot, so a line that is
believed both to rotate and to translate covers every orientation everywhere, while the
paper's second rule, believed to rotate but not to move, covers just its orientations
about its bottom disc. Closures are pure functions of small hashable values, so they are
cached: the same demonstration under the same beliefs is never expanded twice.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

from showme.schema.functions import ANGLES
from showme.service.knowledge.geometry import Pattern, offsets, rotate, translate


@dataclass(frozen=True, slots=True)
class Moves:
    """The ShiftBoard functions a rule is believed to survive."""

    translate_all: bool = False
    offsets: frozenset[tuple[int, int]] = frozenset()
    rotate_all: bool = False
    angles: frozenset[int] = frozenset()

    def any(self) -> bool:
        return self.translate_all or self.rotate_all or bool(self.offsets or self.angles)

    def union(self, other: Moves) -> Moves:
        return Moves(
            translate_all=self.translate_all or other.translate_all,
            offsets=self.offsets | other.offsets,
            rotate_all=self.rotate_all or other.rotate_all,
            angles=self.angles | other.angles,
        )


def _neighbours(member: Pattern, moves: Moves, rows: int, cols: int) -> list[Pattern]:
    found: list[Pattern] = []
    shifts = offsets(member, rows, cols) if moves.translate_all else sorted(moves.offsets)
    for shift in shifts:
        moved = translate(member, shift, rows, cols)
        if moved is not None:
            found.append(moved)
    for angle in ANGLES if moves.rotate_all else sorted(moves.angles):
        turned = rotate(member, angle, rows, cols)
        if turned is not None:
            found.append(turned)
    return found


@lru_cache(maxsize=1 << 16)
def closure(base: Pattern, moves: Moves, rows: int, cols: int) -> frozenset[Pattern]:
    members = {base}
    frontier = [base]
    while frontier:
        member = frontier.pop()
        for found in _neighbours(member, moves, rows, cols):
            if found not in members:
                members.add(found)
                frontier.append(found)
    return frozenset(members)


def single_step(base: Pattern, moves: Moves, rows: int, cols: int) -> list[Pattern]:
    """The boards one function shows about the base alone (a question about one function)."""
    return _neighbours(base, moves, rows, cols)

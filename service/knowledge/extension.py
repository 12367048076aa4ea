"""A rule's extension: the closure of its base under the ShiftBoard functions it believes
(moved, turned, flipped over, spread out along its line).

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
from showme.service.knowledge.geometry import (
    Pattern,
    mirror,
    offsets,
    rotate,
    rotate_offset,
    spread,
    translate,
)


@dataclass(frozen=True, slots=True)
class Moves:
    """The ShiftBoard functions a rule is believed to survive."""

    translate_all: bool = False
    offsets: frozenset[tuple[int, int]] = frozenset()
    rotate_all: bool = False
    angles: frozenset[int] = frozenset()
    mirror: bool = False  # flipped over (`geometry.mirror`)
    spread: bool = False  # along its line with any gaps (`geometry.spread`)

    def any(self) -> bool:
        return (
            self.translate_all
            or self.rotate_all
            or self.mirror
            or self.spread
            or bool(self.offsets or self.angles)
        )

    def union(self, other: Moves) -> Moves:
        return Moves(
            translate_all=self.translate_all or other.translate_all,
            offsets=self.offsets | other.offsets,
            rotate_all=self.rotate_all or other.rotate_all,
            angles=self.angles | other.angles,
            mirror=self.mirror or other.mirror,
            spread=self.spread or other.spread,
        )


def _shape(member: Pattern, cols: int) -> frozenset[tuple[int, int, str]]:
    """The member seen from its pivot: equal for all translations of one another."""
    p_row, p_col = divmod(member.pivot, cols)
    return frozenset(
        (row - p_row, col - p_col, piece)
        for cell, piece in member.pieces
        for row, col in [divmod(cell, cols)]
    )


def _translations(member: Pattern, moves: Moves, rows: int, cols: int) -> list[Pattern]:
    shifts = offsets(member, rows, cols) if moves.translate_all else sorted(moves.offsets)
    return [m for shift in shifts if (m := translate(member, shift, rows, cols)) is not None]


def _rotations(member: Pattern, moves: Moves, rows: int, cols: int) -> list[Pattern]:
    angles = ANGLES if moves.rotate_all else sorted(moves.angles)
    return [m for angle in angles if (m := rotate(member, angle, rows, cols)) is not None]


def _mirrors(member: Pattern, moves: Moves, rows: int, cols: int) -> list[Pattern]:
    flipped = mirror(member, rows, cols) if moves.mirror else None
    found = [flipped] if flipped is not None else []
    return found + spread(member, rows, cols) if moves.spread else found


def _neighbours(member: Pattern, moves: Moves, rows: int, cols: int) -> list[Pattern]:
    return (
        _translations(member, moves, rows, cols)
        + _rotations(member, moves, rows, cols)
        + _mirrors(member, moves, rows, cols)
    )


@lru_cache(maxsize=1 << 16)
def closure(base: Pattern, moves: Moves, rows: int, cols: int) -> frozenset[Pattern]:
    """Fixpoint of the believed moves. Under Translate(All) one member of each shape stands
    for all its translations, so only the first of a shape is translated; every member is
    still rotated, since rotation about a pivot near the edge can differ.

    Under Translate(All) the closure of a base is also the closure of every translation of
    it (each is in the other's, and a closure is closed), so it is worked out once per
    shape, from the shape's translation to the board's corner: a demonstration of the same
    line in another place costs a lookup."""
    if moves.translate_all:
        return _shape_closure(_shape(base, cols), moves, rows, cols)
    if moves.rotate_all and not (moves.offsets or moves.mirror or moves.spread):
        return _turns(base, rows, cols)
    return _fixpoint(base, moves, rows, cols)


def _turns(base: Pattern, rows: int, cols: int) -> frozenset[Pattern]:
    """The closure under Rotate(All) alone: the base and its turns about its pivot, one
    step. Every member keeps the base's pivot and turns compose (a turn of a turn is the
    turn by both angles, on the board when both are), so the fixpoint turns nothing new
    (`tests/unit/test_geometry.py` holds it to `_fixpoint`); a new rule's turned-only
    closure is asked of every question about turning."""
    return frozenset({base, *_rotations(base, Moves(rotate_all=True), rows, cols)})


@lru_cache(maxsize=1 << 12)
def _shape_closure(
    shape: frozenset[tuple[int, int, str]], moves: Moves, rows: int, cols: int
) -> frozenset[Pattern]:
    row0 = -min(d_row for d_row, _, _ in shape)
    col0 = -min(d_col for _, d_col, _ in shape)
    pieces = frozenset(((row0 + r) * cols + col0 + c, piece) for r, c, piece in shape)
    return _fixpoint(Pattern(pivot=row0 * cols + col0, pieces=pieces), moves, rows, cols)


def _fixpoint(base: Pattern, moves: Moves, rows: int, cols: int) -> frozenset[Pattern]:
    members = {base}
    frontier = [base]
    translated: set[frozenset[tuple[int, int, str]]] = set()
    while frontier:
        member = frontier.pop()
        found = _rotations(member, moves, rows, cols) + _mirrors(member, moves, rows, cols)
        shape = _shape(member, cols) if moves.translate_all else None
        if shape is None or shape not in translated:
            found += _translations(member, moves, rows, cols)
            if shape is not None:
                translated.add(shape)
        for new in found:
            if new not in members:
                members.add(new)
                frontier.append(new)
    return frozenset(members)


def single_step(base: Pattern, moves: Moves, rows: int, cols: int) -> list[Pattern]:
    """The boards one function shows about the base alone (a question about one function)."""
    return _neighbours(base, moves, rows, cols)


Shape = frozenset[tuple[int, int]]
#: The turns that keep every shape rigid on a square grid (an eighth turn along the
#: Chebyshev rings keeps a straight line straight but bends an L).
QUARTER_TURNS = (90, 180, -90)


def _normal(offsets: Shape) -> Shape:
    """The shape moved to its corner: equal for all translations of one another."""
    low_row = min(r for r, _ in offsets)
    low_col = min(c for _, c in offsets)
    return frozenset((r - low_row, c - low_col) for r, c in offsets)


@lru_cache(maxsize=1 << 12)
def flips_to_new_shape(cells: tuple[int, ...], pivot: int, cols: int) -> bool:
    """Whether the mirror image of these cells is none of their quarter turns and moves
    (off the board or on it): where it is one, flipping adds nothing to a closure under
    turns and moves. Only the cells count, so pieces that differ (Quarto's) do not make
    a line asymmetric."""
    p_row, p_col = divmod(pivot, cols)
    shape = frozenset((r - p_row, c - p_col) for r, c in (divmod(cell, cols) for cell in cells))
    turns = {_normal(shape)}
    turns |= {_normal(frozenset(rotate_offset(r, c, a) for r, c in shape)) for a in QUARTER_TURNS}
    return _normal(frozenset((r, -c) for r, c in shape)) not in turns

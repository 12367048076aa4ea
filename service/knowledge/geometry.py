"""Patterns and the two ShiftBoard functions that move them: Translate and Rotate.

A pattern is a set of (cell, piece spec) with a pivot: its base's first disc, the lowest
then leftmost, where play starts in Connect Four. Translate moves pattern and pivot
together; Rotate turns the pattern about its pivot. Rotation on a square grid turns every
offset along its Chebyshev ring (the square of cells at the same king distance), one
cell per ring step, so a 45 degree turn maps each king direction to the next one and a
straight line stays a straight line. A result is valid only when every cell stays on
the board.

A turn by 45 degrees keeps a straight line a line and is the paper's turn of a row to a
diagonal (its 2x2 square turned by 45 degrees is the false generalisation a teacher
denies); any other shape, an L or the corners of a square, comes out of it no copy of
itself at all, so it is turned by quarter turns only (`angles_for`), which on the
Chebyshev rings are the rigid quarter turns.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from functools import lru_cache

from showme.schema.functions import ANGLES

Placement = tuple[int, str]


@dataclass(frozen=True, slots=True)
class Pattern:
    pivot: int
    pieces: frozenset[Placement]

    @property
    def cells(self) -> tuple[int, ...]:
        return tuple(sorted(cell for cell, _ in self.pieces))

    def key(self) -> tuple[Placement, ...]:
        """The pattern without its pivot: what a board shows."""
        return tuple(sorted(self.pieces))


def first_cell(cells: tuple[int, ...] | list[int]) -> int:
    """Lowest row, then leftmost column: cell indices already sort that way."""
    return min(cells)


def pattern_from(pieces: tuple[Placement, ...] | list[Placement]) -> Pattern:
    return Pattern(pivot=first_cell([c for c, _ in pieces]), pieces=frozenset(pieces))


def translate(pattern: Pattern, offset: tuple[int, int], rows: int, cols: int) -> Pattern | None:
    d_row, d_col = offset
    moved = []
    for cell, piece in pattern.pieces:
        row, col = divmod(cell, cols)
        row, col = row + d_row, col + d_col
        if not (0 <= row < rows and 0 <= col < cols):
            return None
        moved.append((row * cols + col, piece))
    p_row, p_col = divmod(pattern.pivot, cols)
    pivot = (p_row + d_row) * cols + p_col + d_col
    return Pattern(pivot=pivot, pieces=frozenset(moved))


def offsets(pattern: Pattern, rows: int, cols: int) -> list[tuple[int, int]]:
    """Every non-zero offset that keeps the whole pattern on the board."""
    coords = [divmod(cell, cols) for cell, _ in pattern.pieces]
    lo_r = -min(r for r, _ in coords)
    hi_r = rows - 1 - max(r for r, _ in coords)
    lo_c = -min(c for _, c in coords)
    hi_c = cols - 1 - max(c for _, c in coords)
    return [
        (dr, dc)
        for dr in range(lo_r, hi_r + 1)
        for dc in range(lo_c, hi_c + 1)
        if (dr, dc) != (0, 0)
    ]


def _ring_step(x: int, y: int, n: int) -> tuple[int, int]:
    """One cell counter-clockwise along the ring of half-width n (x: column, y: row)."""
    if x == n and y < n:
        return x, y + 1
    if y == n and x > -n:
        return x - 1, y
    if x == -n and y > -n:
        return x, y - 1
    return x + 1, y


@lru_cache(maxsize=1 << 14)
def rotate_offset(d_row: int, d_col: int, angle: int) -> tuple[int, int]:
    steps = (angle // 45) % 8
    x, y = d_col, d_row
    n = max(abs(x), abs(y))
    if n == 0:
        return 0, 0
    for _ in range(steps * n):
        x, y = _ring_step(x, y, n)
    return y, x


#: The turns that keep every shape a rigid copy of itself.
QUARTER_TURNS = tuple(a for a in ANGLES if a % 90 == 0)


def angles_for(pattern: Pattern, cols: int) -> tuple[int, ...]:
    """The angles a pattern may be turned by: every eighth of a turn for a straight line
    (its cells on one row, column or diagonal, touching or not), a single piece and the
    2x2 square; quarter turns for every other shape."""
    return _angles_for(pattern.pieces, cols)


@lru_cache(maxsize=1 << 14)
def _angles_for(pieces: frozenset[Placement], cols: int) -> tuple[int, ...]:
    coords = sorted(divmod(cell, cols) for cell, _ in pieces)
    row0, col0 = coords[0]
    steps = [(row - row0, col - col0) for row, col in coords[1:]]
    for d_row, d_col in ((0, 1), (1, 0), (1, 1), (1, -1)):
        if all(r * d_col == c * d_row for r, c in steps):  # every step along this direction
            return ANGLES
    if set(steps) == {(0, 1), (1, 0), (1, 1)}:
        return ANGLES
    return QUARTER_TURNS


def rotate(pattern: Pattern, angle: int, rows: int, cols: int) -> Pattern | None:
    """The pattern turned about its pivot, or None: off the board, or an angle that does
    not keep this pattern's shape (`angles_for`)."""
    if angle % 90 and angle not in angles_for(pattern, cols):
        return None
    cells = rows * cols
    pivot = pattern.pivot
    if not 0 <= pivot < cells or any(not 0 <= cell < cells for cell, _ in pattern.pieces):
        return _rotate_about(pattern, angle, rows, cols)
    where = _turned_cells(rows, cols, (angle // 45) % 8)[pivot]
    turned = []
    for cell, piece in pattern.pieces:
        target = where[cell]
        if target < 0:
            return None
        turned.append((target, piece))
    return Pattern(pivot=pivot, pieces=frozenset(turned))


@lru_cache(maxsize=256)
def _turned_cells(rows: int, cols: int, steps: int) -> tuple[tuple[int, ...], ...]:
    """Per pivot, per cell: where `steps` eighths of a turn about the pivot take the cell
    (-1: off the board). Closures rotate thousands of members; this is `_rotate_about`
    worked out once per board size and angle."""
    # Each offset's turn once (a 15x15 board has 841 offsets and 50,625 pivot-cell pairs).
    turned = {
        (d_row, d_col): rotate_offset(d_row, d_col, steps * 45)
        for d_row in range(1 - rows, rows)
        for d_col in range(1 - cols, cols)
    }
    coords = [divmod(cell, cols) for cell in range(rows * cols)]
    table = []
    for p_row, p_col in coords:
        row_of = []
        for row, col in coords:
            d_row, d_col = turned[(row - p_row, col - p_col)]
            row, col = p_row + d_row, p_col + d_col
            row_of.append(row * cols + col if 0 <= row < rows and 0 <= col < cols else -1)
        table.append(tuple(row_of))
    return tuple(table)


def _rotate_about(pattern: Pattern, angle: int, rows: int, cols: int) -> Pattern | None:
    p_row, p_col = divmod(pattern.pivot, cols)
    turned = []
    for cell, piece in pattern.pieces:
        row, col = divmod(cell, cols)
        d_row, d_col = rotate_offset(row - p_row, col - p_col, angle)
        row, col = p_row + d_row, p_col + d_col
        if not (0 <= row < rows and 0 <= col < cols):
            return None
        turned.append((row * cols + col, piece))
    return Pattern(pivot=pattern.pivot, pieces=frozenset(turned))


def mirror(pattern: Pattern, rows: int, cols: int) -> Pattern | None:
    """The pattern flipped over: reflected in the column of its pivot, so the pivot stays
    where it is, as under Rotate, and every piece keeps its row (under gravity the
    mirror image stands on the same supports). None when a cell leaves the board."""
    p_col = pattern.pivot % cols
    flipped = []
    for cell, piece in pattern.pieces:
        row, col = divmod(cell, cols)
        col = 2 * p_col - col
        if not 0 <= col < cols:
            return None
        flipped.append((row * cols + col, piece))
    return Pattern(pivot=pattern.pivot, pieces=frozenset(flipped))


def continuation(pattern: Pattern, rows: int, cols: int) -> tuple[int, ...]:
    """The cells that would make a straight line of the pattern longer: one step beyond
    each end along its direction (those on the board). Nothing for any other shape."""
    coords = sorted(divmod(cell, cols) for cell in pattern.cells)
    if len(coords) < 2:
        return ()
    step = (coords[1][0] - coords[0][0], coords[1][1] - coords[0][1])
    if max(abs(step[0]), abs(step[1])) != 1 or any(
        (b[0] - a[0], b[1] - a[1]) != step for a, b in itertools.pairwise(coords)
    ):
        return ()
    ends = [
        (coords[0][0] - step[0], coords[0][1] - step[1]),
        (coords[-1][0] + step[0], coords[-1][1] + step[1]),
    ]
    return tuple(r * cols + c for r, c in ends if 0 <= r < rows and 0 <= c < cols)


def line_step(pattern: Pattern, cols: int) -> tuple[int, int] | None:
    """The king step along which every cell of the pattern lies on one straight line,
    touching or not (lowest cell first); None for any other shape, or a single piece."""
    coords = sorted(divmod(cell, cols) for cell in pattern.cells)
    if len(coords) < 2:
        return None
    (row0, col0), (row1, col1) = coords[0], coords[1]
    d_row, d_col = row1 - row0, col1 - col0
    size = max(abs(d_row), abs(d_col))
    if (d_row, d_col) not in {(size * r, size * c) for r, c in ((0, 1), (1, 0), (1, 1), (1, -1))}:
        return None
    step = (d_row // size, d_col // size)
    for row, col in coords[2:]:
        k_row, k_col = row - row0, col - col0
        along = max(abs(k_row), abs(k_col))
        if (k_row, k_col) != (along * step[0], along * step[1]):
            return None
    return step


def spread(pattern: Pattern, rows: int, cols: int) -> list[Pattern]:
    """The pattern's pieces on every other choice of as many cells of its own straight
    line across the board, in the same order along it, touching or not: what "the gap
    does not matter" makes of it. Each keeps its first cell as its pivot. Nothing for
    a pattern that is no line."""
    step = line_step(pattern, cols)
    if step is None:
        return []
    pieces = sorted(pattern.pieces)
    row, col = divmod(pieces[0][0], cols)
    while 0 <= row - step[0] < rows and 0 <= col - step[1] < cols:
        row, col = row - step[0], col - step[1]
    line = []
    while 0 <= row < rows and 0 <= col < cols:
        line.append(row * cols + col)
        row, col = row + step[0], col + step[1]
    if step[1] < 0:  # the anti-diagonal runs up to the left: its cells rise, as `pieces`
        line.sort()
    found = []
    for cells in itertools.combinations(line, len(pieces)):
        moved = frozenset(zip(cells, (code for _, code in pieces), strict=True))
        if moved != pattern.pieces:
            found.append(Pattern(pivot=cells[0], pieces=moved))
    return found

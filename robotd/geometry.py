"""The Connect Four board, table and robot placement in the world, in metres.

Proportions follow the retail board: 7 x 6 holes, 36.5 mm apart across and 33 mm apart
upwards (discs of 33 mm diameter, 6 mm thick, stack directly on one another), two thin
blue plates 7.5 mm apart that the discs slide between, separated per column by thin walls.
Baxter stands at the origin facing +x; the board stands on a table in front of it, its
front plate facing the robot. Column 0 is on the robot's left (+y), which is the left of
the head camera's image; row 0 is the bottom.
Everything here is a pure function of these numbers so that perception, rendering and the
arm agree on where a cell is.
"""

from __future__ import annotations

from dataclasses import dataclass

ROWS = 6
COLS = 7

DISC_RADIUS = 0.0165
COL_PITCH = 0.0365
ROW_PITCH = 2 * DISC_RADIUS
"""Rows are one disc apart: a disc rests on the one below, so that is where the holes are."""
HOLE_RADIUS = 0.0140
DISC_THICKNESS = 0.0060
PLATE_THICKNESS = 0.0030
SLOT_GAP = 0.0075
DIVIDER = 0.0020
SIDE_MARGIN = 0.0140
BOTTOM_MARGIN = 0.0140
TOP_MARGIN = 0.0100

FRAME_WIDTH = COLS * COL_PITCH + 2 * SIDE_MARGIN
FRAME_HEIGHT = ROWS * ROW_PITCH + BOTTOM_MARGIN + TOP_MARGIN
FRAME_DEPTH = 2 * PLATE_THICKNESS + SLOT_GAP

TABLE_TOP = 0.80
TABLE_SIZE = (0.70, 1.20, 0.04)
FOOT_HEIGHT = 0.030
BOARD_X = 0.78
"""Distance from Baxter's torso axis to the board's mid-plane, within the arm's reach."""

BAXTER_BASE_Z = 0.926
"""Height of Baxter's torso frame when its pedestal stands on the floor."""

FRAME_BOTTOM_Z = TABLE_TOP + FOOT_HEIGHT
FRONT_X = BOARD_X - FRAME_DEPTH / 2
"""The plane of the front plate's outer face, the one the camera sees."""


@dataclass(frozen=True)
class Point:
    x: float
    y: float
    z: float

    def as_tuple(self) -> tuple[float, float, float]:
        return (self.x, self.y, self.z)


def column_y(col: int) -> float:
    """World y of a column's axis: column 0 is the robot's left."""
    return (COLS / 2 - 0.5 - col) * COL_PITCH


def row_z(row: int) -> float:
    return FRAME_BOTTOM_Z + BOTTOM_MARGIN + (row + 0.5) * ROW_PITCH


def cell_centre(row: int, col: int) -> Point:
    """Where a disc resting in this cell has its centre."""
    return Point(BOARD_X, column_y(col), row_z(row))


def frame_corners() -> tuple[Point, Point, Point, Point]:
    """The front plate's outer corners: top-left, top-right, bottom-right, bottom-left."""
    left, right = FRAME_WIDTH / 2, -FRAME_WIDTH / 2
    top, bottom = FRAME_BOTTOM_Z + FRAME_HEIGHT, FRAME_BOTTOM_Z
    return (
        Point(FRONT_X, left, top),
        Point(FRONT_X, right, top),
        Point(FRONT_X, right, bottom),
        Point(FRONT_X, left, bottom),
    )


def frame_centre() -> Point:
    return Point(BOARD_X, 0.0, FRAME_BOTTOM_Z + FRAME_HEIGHT / 2)


def above_column(col: int, clearance: float = 0.030) -> Point:
    """Where a held disc's centre waits before it is let go into a column."""
    top = FRAME_BOTTOM_Z + FRAME_HEIGHT
    return Point(BOARD_X, column_y(col), top + DISC_RADIUS + clearance)


def hole_grid_in_frame() -> tuple[float, float, float, float]:
    """Hole layout on the front plate as fractions of the frame, for perception.

    Returns (first column centre from the left, column pitch, first row centre from the
    top, row pitch), each as a fraction of the frame's width or height.
    """
    return (
        (SIDE_MARGIN + COL_PITCH / 2) / FRAME_WIDTH,
        COL_PITCH / FRAME_WIDTH,
        (TOP_MARGIN + ROW_PITCH / 2) / FRAME_HEIGHT,
        ROW_PITCH / FRAME_HEIGHT,
    )

"""Triangles of a board plate with round holes, computed rather than loaded from a file.

PyBullet's primitives have no holes, and the holes are what makes a Connect Four board look
like one (and what the camera sees discs through). Each cell is a rectangular ring between its
round hole and the square around it; the margins are plain strips. Both faces are emitted,
each with its own normal and in both windings, so the plate is lit and drawn correctly from
either side.
"""

from __future__ import annotations

import math

from showme.robotd import geometry as g

Vec3 = tuple[float, float, float]
SEGMENTS = 32
"""Hole segments; the cell's corners are added as spokes of their own."""


def _ring_angles() -> list[float]:
    """Angles of the ring's spokes: evenly spaced, plus the four corners of the cell."""
    corner = math.atan2(g.ROW_PITCH, g.COL_PITCH)
    corners = [corner, math.pi - corner, math.pi + corner, 2 * math.pi - corner]
    even = [2 * math.pi * k / SEGMENTS for k in range(SEGMENTS)]
    return sorted(even + corners)


def _cell_ring(cu: float, cv: float) -> tuple[list[tuple[float, float]], list[int]]:
    """(u, v) points of one cell's ring and its triangles, indices local to the cell."""
    half_u, half_v = g.COL_PITCH / 2, g.ROW_PITCH / 2
    angles = _ring_angles()
    points: list[tuple[float, float]] = []
    for angle in angles:
        cos, sin = math.cos(angle), math.sin(angle)
        reach = min(half_u / max(abs(cos), 1e-12), half_v / max(abs(sin), 1e-12))
        points.append((cu + g.HOLE_RADIUS * cos, cv + g.HOLE_RADIUS * sin))
        points.append((cu + reach * cos, cv + reach * sin))
    count = 2 * len(angles)
    triangles: list[int] = []
    for k in range(len(angles)):
        inner, outer = 2 * k, 2 * k + 1
        nxt_inner, nxt_outer = (2 * k + 2) % count, (2 * k + 3) % count
        triangles += [inner, outer, nxt_outer, inner, nxt_outer, nxt_inner]
    return points, triangles


def _margin_quads() -> list[tuple[float, float, float, float]]:
    """(u0, v0, u1, v1) strips around the hole grid, in plate coordinates."""
    w, h = g.FRAME_WIDTH / 2, g.FRAME_HEIGHT / 2
    grid_left, grid_right = -w + g.SIDE_MARGIN, w - g.SIDE_MARGIN
    grid_bottom, grid_top = -h + g.BOTTOM_MARGIN, h - g.TOP_MARGIN
    return [
        (-w, -h, w, grid_bottom),
        (-w, grid_top, w, h),
        (-w, grid_bottom, grid_left, grid_top),
        (grid_right, grid_bottom, w, grid_top),
    ]


def plate_face_2d() -> tuple[list[tuple[float, float]], list[int]]:
    """The plate outline with holes, in (u, v) = (left-right, up-down) about its centre.

    u grows to the robot's right (world -y), v grows upwards; triangles wind counter-clockwise
    seen from the front.
    """
    points: list[tuple[float, float]] = []
    triangles: list[int] = []
    u0 = -g.FRAME_WIDTH / 2 + g.SIDE_MARGIN + g.COL_PITCH / 2
    v0 = -g.FRAME_HEIGHT / 2 + g.BOTTOM_MARGIN + g.ROW_PITCH / 2
    for row in range(g.ROWS):
        for col in range(g.COLS):
            ring, tris = _cell_ring(u0 + col * g.COL_PITCH, v0 + row * g.ROW_PITCH)
            triangles += [len(points) + i for i in tris]
            points += ring
    for a_u, a_v, b_u, b_v in _margin_quads():
        base = len(points)
        points += [(a_u, a_v), (b_u, a_v), (b_u, b_v), (a_u, b_v)]
        triangles += [base, base + 1, base + 2, base, base + 2, base + 3]
    return points, triangles


def plate_mesh(thickness: float) -> tuple[list[Vec3], list[int], list[Vec3]]:
    """Vertices, triangle indices and normals of a plate whose faces look along -x and +x.

    Plate coordinates map to the body frame as x = depth, y = -u, z = v.
    """
    points, triangles = plate_face_2d()
    vertices: list[Vec3] = []
    normals: list[Vec3] = []
    indices: list[int] = []
    for depth, normal in ((-thickness / 2, -1.0), (thickness / 2, 1.0)):
        base = len(vertices)
        vertices += [(depth, -u, v) for u, v in points]
        normals += [(normal, 0.0, 0.0)] * len(points)
        for t in range(0, len(triangles), 3):
            a, b, c = triangles[t : t + 3]
            # Both windings: the CPU renderer culls by winding, and a face must show
            # whichever way the camera is turned.
            indices += [base + a, base + b, base + c, base + a, base + c, base + b]
    return vertices, indices, normals

"""From a camera image to a Connect Four board, with no help from a person.

`detect_board(image)` is pure: a BGR image in, a `BoardObservation` out, nothing else read
or changed, so it is tested on saved PNGs as well as on fresh renders. The steps:

1. the blue frame: the largest region of blue hue (hue survives changes of light better
   than brightness does);
2. its four corners: the region's convex outline reduced to four vertices, then each side
   re-fitted as a line through all the outline points near it, and the corners taken as the
   lines' intersections (sub-pixel, and robust to the odd notch in the outline);
3. perspective rectification of the frame to a metric image, 1 px per mm, done twice: the
   outline seen from above includes the back plate's top edge, so the top corners are
   moved down to where the plate's solid web between the holes matches the image best;
4. a check that what was rectified really is a board: blue between the holes and not blue
   in most of them; a blue box or a blue sky does not pass;
5. every cell classified from the pixels near its hole's centre: red or yellow if most of
   them have that hue and enough colour, empty otherwise; the share of agreeing pixels is
   the cell's confidence.

An image without a board raises `NoBoardError` with the reason: perception never guesses.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from showme.robotd import geometry as g
from showme.schema.board import Board

PX_PER_M = 1000.0
BLUE_LOW, BLUE_HIGH = (95, 80, 30), (135, 255, 255)
MIN_FRAME_SHARE = 0.004
"""The frame must cover at least this share of the image to be looked at."""
SAMPLE_RADIUS = 0.5 * g.HOLE_RADIUS
MIN_WEB_BLUE = 0.75
MAX_HOLES_BLUE = 0.5

Image = NDArray[np.uint8]
Corners = tuple[tuple[float, float], tuple[float, float], tuple[float, float], tuple[float, float]]


class NoBoardError(ValueError):
    """No Connect Four board could be found in the image; the message says why."""


@dataclass(frozen=True)
class BoardObservation:
    """What the camera saw: the board, how sure each cell is, where the frame was."""

    board: Board
    confidence: tuple[float, ...]
    corners: Corners

    @property
    def min_confidence(self) -> float:
        return min(self.confidence)


def rectified_size() -> tuple[int, int]:
    return round(g.FRAME_WIDTH * PX_PER_M), round(g.FRAME_HEIGHT * PX_PER_M)


def hole_centre_px(row: int, col: int) -> tuple[float, float]:
    """A hole's centre in the rectified image (x right, y down, row 0 at the bottom)."""
    x = (g.SIDE_MARGIN + (col + 0.5) * g.COL_PITCH) * PX_PER_M
    y = (g.TOP_MARGIN + (g.ROWS - 1 - row + 0.5) * g.ROW_PITCH) * PX_PER_M
    return x, y


@functools.cache
def _cell_masks() -> tuple[NDArray[np.bool_], ...]:
    """One boolean mask per cell: the pixels near its hole's centre."""
    width, height = rectified_size()
    ys, xs = np.mgrid[0:height, 0:width]
    masks = []
    for cell in range(g.ROWS * g.COLS):
        cx, cy = hole_centre_px(*divmod(cell, g.COLS))
        masks.append((xs - cx) ** 2 + (ys - cy) ** 2 <= (SAMPLE_RADIUS * PX_PER_M) ** 2)
    return tuple(masks)


@functools.cache
def _web_points() -> NDArray[np.intp]:
    """Points of the frame between neighbouring holes, which must be blue on a board."""
    points = []
    for row in range(g.ROWS):
        for col in range(g.COLS + 1):
            x, y = hole_centre_px(row, 0)
            x = (g.SIDE_MARGIN + col * g.COL_PITCH) * PX_PER_M
            if col in (0, g.COLS):
                x += (g.SIDE_MARGIN / 2) * PX_PER_M * (-1 if col == 0 else 1)
            points.append((round(y), round(x)))
    return np.array(points, dtype=np.intp)


def _frame_contour(blue: NDArray[Any]) -> NDArray[np.int32]:
    import cv2

    contours, _ = cv2.findContours(blue, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    if not contours:
        raise NoBoardError("no board: nothing blue like a Connect Four frame in the image")
    largest = max(contours, key=cv2.contourArea)
    if cv2.contourArea(largest) < MIN_FRAME_SHARE * blue.shape[0] * blue.shape[1]:
        raise NoBoardError("no board: the largest blue region is too small to be a frame")
    x, y, w, h = cv2.boundingRect(largest)
    if x <= 0 or y <= 0 or x + w >= blue.shape[1] or y + h >= blue.shape[0]:
        # A frame cut by the image's edge would be read with invented corners.
        raise NoBoardError("no board wholly in view: the blue region runs off the image")
    return np.asarray(largest, dtype=np.int32)


def _four_corners(contour: NDArray[np.int32]) -> NDArray[np.float64]:
    """The outline's four vertices, ordered top-left, top-right, bottom-right, bottom-left."""
    import cv2

    hull = cv2.convexHull(contour)
    perimeter = cv2.arcLength(hull, True)
    for share in (0.01, 0.02, 0.03, 0.05, 0.08):
        approx = cv2.approxPolyDP(hull, share * perimeter, True).reshape(-1, 2)
        if len(approx) == 4:
            break
    else:
        raise NoBoardError("no board: the blue region does not have four corners")
    quad = approx.astype(np.float64)
    centre = quad.mean(axis=0)
    angles = np.arctan2(quad[:, 1] - centre[1], quad[:, 0] - centre[0])
    quad = quad[np.argsort(angles)]  # clockwise on screen, starting anywhere
    start = int(np.argmin(quad.sum(axis=1)))
    return np.roll(quad, -start, axis=0)


def _refit_sides(contour: NDArray[np.int32], quad: NDArray[np.float64]) -> NDArray[np.float64]:
    """Corners as intersections of lines fitted to the outline points along each side."""
    import cv2

    points = contour.reshape(-1, 2).astype(np.float64)
    lines = []
    for k in range(4):
        a, b = quad[k], quad[(k + 1) % 4]
        side = b - a
        length = float(np.linalg.norm(side))
        normal = np.array([-side[1], side[0]]) / length
        along = (points - a) @ side / length**2
        near = (np.abs((points - a) @ normal) < 3.0) & (along > 0.1) & (along < 0.9)
        if near.sum() < 10:
            return quad
        vx, vy, x0, y0 = cv2.fitLine(
            points[near].astype(np.float32), cv2.DIST_HUBER, 0, 0.01, 0.01
        ).ravel()
        lines.append((np.array([x0, y0]), np.array([vx, vy])))
    corners = []
    for k in range(4):
        (p, u), (q, v) = lines[k - 1], lines[k]
        matrix = np.array([u, -v]).T
        if abs(np.linalg.det(matrix)) < 1e-6:
            return quad
        t = np.linalg.solve(matrix, q - p)
        corners.append(p + t[0] * u)
    return np.array(corners)


def _homography(quad: NDArray[np.float64]) -> NDArray[np.float64]:
    """The map from image pixels to the rectified frame, for a quad TL, TR, BR, BL."""
    import cv2

    width, height = rectified_size()
    target = np.array([[0, 0], [width, 0], [width, height], [0, height]], dtype=np.float32)
    return np.asarray(cv2.getPerspectiveTransform(quad.astype(np.float32), target))


def _rectify(image: Image, homography: NDArray[np.float64]) -> Image:
    import cv2

    return np.asarray(
        cv2.warpPerspective(image, homography, rectified_size(), flags=cv2.INTER_LINEAR),
        dtype=np.uint8,
    )


@functools.cache
def _plate_pattern() -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(x, y) of rectified pixels of the solid plate, and of the middles of the holes."""
    width, height = rectified_size()
    ys, xs = np.mgrid[2 : height - 2 : 2, 2 : width - 2 : 2]
    solid = np.ones(xs.shape, dtype=bool)
    middle = np.zeros(xs.shape, dtype=bool)
    for cell in range(g.ROWS * g.COLS):
        cx, cy = hole_centre_px(*divmod(cell, g.COLS))
        distance = (xs - cx) ** 2 + (ys - cy) ** 2
        solid &= distance > ((g.HOLE_RADIUS + 0.0005) * PX_PER_M) ** 2
        middle |= distance <= (SAMPLE_RADIUS * PX_PER_M) ** 2

    def points(mask: NDArray[np.bool_]) -> NDArray[np.float64]:
        return np.stack([xs[mask], ys[mask]], axis=1).astype(np.float64)

    return points(solid), points(middle)


def _lower_top_edge(
    blue: NDArray[np.bool_], homography: NDArray[np.float64], quad: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Move the top corners down onto the front plate's top edge.

    Seen from above, the back plate's top edge shows above the front plate's, so the blue
    outline is taller than the front plate. The true top is where the plate pattern lines up
    best with the image: solid plate blue, the middles of the holes not blue.
    """
    width, height = rectified_size()
    solid, middle = _plate_pattern()

    def share_blue(points: NDArray[np.float64], tops: NDArray[np.float64]) -> NDArray[Any]:
        xs = np.clip(points[:, 0].round().astype(np.intp), 0, width - 1)
        ys = tops[:, None] + points[None, :, 1] * (height - tops[:, None]) / height
        rows = np.clip(ys.round().astype(np.intp), 0, height - 1)  # an index, not a float
        return np.asarray(blue[rows, xs[None, :]].mean(axis=1))

    best = 0.0
    for step, span in ((2.0, 0.12 * height), (0.5, 2.0)):  # coarse, then fine around it
        tops = np.arange(max(0.0, best - span), best + span + step, step)
        scores = share_blue(solid, tops) - share_blue(middle, tops)
        best = float(tops[int(np.argmax(scores))])
    inverse = np.linalg.inv(homography)
    refined = quad.copy()
    for k, x in ((0, 0.0), (1, float(width))):
        point = inverse @ np.array([x, best, 1.0])
        refined[k] = point[:2] / point[2]
    return refined


def _hue_classes(hsv: Image) -> tuple[NDArray[np.bool_], NDArray[np.bool_], NDArray[np.bool_]]:
    """Per pixel: red, yellow, blue, judged by hue with enough saturation and brightness."""
    hue, sat, val = hsv[:, :, 0], hsv[:, :, 1], hsv[:, :, 2]
    coloured = (sat >= 90) & (val >= 45)
    red = coloured & ((hue <= 9) | (hue >= 168))
    yellow = coloured & (hue >= 16) & (hue <= 40) & (val >= 80)
    blue = (hue >= BLUE_LOW[0]) & (hue <= BLUE_HIGH[0]) & (sat >= BLUE_LOW[1]) & (val >= 30)
    return red, yellow, blue


def _check_board_pattern(blue: NDArray[np.bool_]) -> None:
    web = _web_points()
    web_blue = float(blue[web[:, 0], web[:, 1]].mean())
    holes_blue = float(np.mean([blue[m].mean() for m in _cell_masks()]))
    if web_blue < MIN_WEB_BLUE or holes_blue > MAX_HOLES_BLUE:
        raise NoBoardError(
            "no board: the blue region has no 7 x 6 grid of holes "
            f"(frame {web_blue:.0%} blue between holes, holes {holes_blue:.0%} blue)"
        )


def detect_board(image: Image) -> BoardObservation:
    """Find the board in a BGR image and read every cell; raise NoBoardError if there is none."""
    import cv2

    if image.ndim != 3 or image.shape[2] != 3:
        raise NoBoardError("no board: expected a colour image")
    hsv = cv2.cvtColor(image, cv2.COLOR_BGR2HSV)
    blue = cv2.inRange(hsv, BLUE_LOW, BLUE_HIGH)
    blue = cv2.morphologyEx(blue, cv2.MORPH_OPEN, np.ones((3, 3), np.uint8))
    contour = _frame_contour(blue)
    quad = _refit_sides(contour, _four_corners(contour))
    first = np.asarray(
        cv2.cvtColor(_rectify(image, _homography(quad)), cv2.COLOR_BGR2HSV), np.uint8
    )
    quad = _lower_top_edge(_hue_classes(first)[2], _homography(quad), quad)
    rectified = np.asarray(
        cv2.cvtColor(_rectify(image, _homography(quad)), cv2.COLOR_BGR2HSV), np.uint8
    )
    red, yellow, blue_px = _hue_classes(rectified)
    _check_board_pattern(blue_px)
    cells: list[tuple[str, ...]] = []
    confidence: list[float] = []
    for mask in _cell_masks():
        shares = {"R": float(red[mask].mean()), "Y": float(yellow[mask].mean())}
        piece = max(shares, key=lambda k: shares[k])
        if shares[piece] > 0.5:
            cells.append((piece,))
            confidence.append(shares[piece])
        else:
            cells.append(())
            confidence.append(1.0 - max(shares.values()))
    board = Board(rows=g.ROWS, cols=g.COLS, cells=tuple(cells))
    corners = tuple((float(x), float(y)) for x, y in quad)
    return BoardObservation(board=board, confidence=tuple(confidence), corners=corners)  # type: ignore[arg-type]

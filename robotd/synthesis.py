"""Pictures of hypothetical boards, for the robot's visual questions.

Two kinds: the board set up in the simulated scene and seen by the same camera that
perception reads (so a question shows what the robot would see), and a clean 2-D diagram,
as an image for reports and as coloured text for terminals. The question code only asks
for legal boards; these functions check it anyway, because an impossible picture would be
a lie told to the teacher.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from showme.robotd import geometry as g
from showme.robotd.camera import CameraPose, Light, capture, head_camera_pose
from showme.robotd.scene import Scene
from showme.schema.board import Board, require_valid
from showme.schema.game import CONNECT4

Image = NDArray[np.uint8]
DIAGRAM_BGR = {"Y": (20, 210, 250), "R": (30, 30, 210), None: (245, 245, 245)}
FRAME_BGR = (190, 80, 20)
TEXT_STYLE = {"Y": "bold yellow", "R": "bold red", None: "grey50"}


def render_board(
    scene: Scene, board: Board, pose: CameraPose | None = None, light: Light | None = None
) -> Image:
    """The board set up in the scene, as the head camera sees it (BGR); the game on the
    table is left as it was."""
    require_valid(CONNECT4, board)
    with scene.hypothetical():
        scene.show(board)
        return capture(scene, pose or head_camera_pose(scene), light or Light())


def encode_png(image: Image) -> bytes:
    import cv2

    ok, data = cv2.imencode(".png", image)
    if not ok:
        raise RuntimeError("OpenCV could not encode the image as PNG")
    return bytes(data.tobytes())


def diagram_image(board: Board, cell_px: int = 60) -> Image:
    """A flat picture of the board: blue frame, round holes, row 0 at the bottom."""
    import cv2

    require_valid(CONNECT4, board)
    margin = cell_px // 4
    width, height = g.COLS * cell_px + 2 * margin, g.ROWS * cell_px + 2 * margin
    image = np.full((height, width, 3), FRAME_BGR, dtype=np.uint8)
    radius = int(cell_px * g.HOLE_RADIUS / g.COL_PITCH)
    for cell in range(board.rows * board.cols):
        row, col = board.row_col(cell)
        centre = (
            margin + col * cell_px + cell_px // 2,
            margin + (g.ROWS - 1 - row) * cell_px + cell_px // 2,
        )
        cv2.circle(image, centre, radius, DIAGRAM_BGR[board.top(cell)], -1, cv2.LINE_AA)
    return image


def diagram_text(board: Board) -> str:
    """Rich markup of the board for a terminal: top row first, columns numbered."""
    require_valid(CONNECT4, board)
    lines = []
    for row in reversed(range(board.rows)):
        marks = []
        for col in range(board.cols):
            piece = board.top(row * board.cols + col)
            glyph = "●" if piece else "·"
            marks.append(f"[{TEXT_STYLE[piece]}]{glyph}[/]")
        lines.append("[blue]│[/] " + " ".join(marks) + " [blue]│[/]")
    lines.append("  " + " ".join(str(c) for c in range(board.cols)))
    return "\n".join(lines)

"""The two robots the robot daemon can drive, both behind the one robot port
(`showme.schema.ports.Robot`: observe the board, place a disc, render a board, reset).

`PyBulletBackend` adapts the robotd library (the Baxter scene, its head camera and the
OpenCV perception) when it is installed; `SymbolicBackend` keeps the board in memory and
draws a flat 2-D picture with OpenCV, so `--no-robot` runs anywhere. Every image the
symbolic robot makes says so in its corner: nobody should take it for the camera's.
"""

from __future__ import annotations

import logging
from typing import TYPE_CHECKING, Any

from showme.schema.board import Board, require_valid
from showme.schema.game import GameSpec, game_spec
from showme.schema.ports import Robot

if TYPE_CHECKING:
    from numpy.typing import NDArray

    from showme.robotd.scene import Scene

log = logging.getLogger(__name__)


class RobotError(RuntimeError):
    """The robot cannot do what was asked (a full column, no board in view, ...)."""


_BGR = {"Y": (20, 210, 250), "R": (30, 30, 210), "X": (200, 160, 40), "O": (160, 60, 200)}


def diagram_png(spec: GameSpec, board: Board, cell_px: int = 60) -> bytes:
    """A flat picture of any game's board, labelled as symbolic (no camera involved)."""
    import cv2
    import numpy as np

    margin, label = cell_px // 4, 22
    width = board.cols * cell_px + 2 * margin
    height = board.rows * cell_px + 2 * margin + label
    image = np.full((height, width, 3), (190, 80, 20), dtype=np.uint8)
    for cell in range(board.rows * board.cols):
        row, col = board.row_col(cell)
        centre = (
            margin + col * cell_px + cell_px // 2,
            label + margin + (board.rows - 1 - row) * cell_px + cell_px // 2,
        )
        piece = board.top(cell)
        colour = _BGR.get(piece[0] if piece else "", (245, 245, 245))
        cv2.circle(image, centre, int(cell_px * 0.4), colour, -1, cv2.LINE_AA)
        if piece and piece[0] not in _BGR:
            cv2.putText(
                image,
                piece,
                (centre[0] - 18, centre[1] + 5),
                cv2.FONT_HERSHEY_SIMPLEX,
                0.45,
                (0, 0, 0),
                1,
                cv2.LINE_AA,
            )
    cv2.putText(
        image,
        f"SYMBOLIC (no camera) - {spec.title}",
        (6, 16),
        cv2.FONT_HERSHEY_SIMPLEX,
        0.5,
        (255, 255, 255),
        1,
        cv2.LINE_AA,
    )
    ok, data = cv2.imencode(".png", image)
    if not ok:
        raise RobotError("OpenCV could not encode the picture")
    return bytes(data.tobytes())


def on_connect4_board(spec: GameSpec) -> bool:
    """The game is played with Connect Four's discs on its board, the one in the scene:
    6 x 7, gravity, yellow and red discs."""
    four = game_spec("connect4")
    return (spec.rows, spec.cols, spec.gravity, spec.stacking, spec.features) == (
        four.rows,
        four.cols,
        four.gravity,
        four.stacking,
        four.features,
    )


class SymbolicBackend:
    """A board in memory: discs fall to the lowest free row, observe returns the board."""

    source = "symbolic"

    def __init__(self, game: str = "connect4") -> None:
        self.spec = game_spec(game)
        self.board = Board.empty(self.spec)

    def observe(self) -> Board:
        return self.board

    def place(self, column: int, piece: str, by: str = "hand") -> int | None:
        if not 0 <= column < self.spec.cols:
            raise RobotError(f"there is no column {column}")
        for row in range(self.spec.rows):
            cell = row * self.spec.cols + column
            if not self.board.cells[cell]:
                self.board = require_valid(self.spec, self.board.place(cell, piece))
                return row
        raise RobotError(f"column {column} is full")

    def render(self, board: Board, game: str = "connect4") -> bytes:
        spec = game_spec(game)
        return diagram_png(spec, require_valid(spec, board))

    def reset(self) -> None:
        self.board = Board.empty(self.spec)


class PyBulletBackend:
    """The robotd library's Baxter scene behind the port: placements by hand or arm go
    through physics, observe reads the head camera through the OpenCV pipeline, render
    sets a hypothetical board up in the same scene and photographs it."""

    source = "camera"

    def __init__(self, scene: Scene) -> None:
        self.scene = scene

    @classmethod
    def load(cls, gui: bool = False) -> PyBulletBackend:
        """The scene, built now (Baxter load included); ImportError when the library is absent."""
        from showme.robotd.scene import load_scene

        return cls(load_scene(gui=gui))

    def _capture(self) -> NDArray[Any]:
        from showme.robotd.camera import capture, head_camera_pose

        self.scene.rest_arms()
        return capture(self.scene, head_camera_pose(self.scene))

    def observe(self) -> Board:
        from showme.robotd.perception import detect_board

        try:
            return detect_board(self._capture()).board
        except ValueError as error:
            raise RobotError(str(error)) from error

    def place(self, column: int, piece: str, by: str = "hand") -> int | None:
        from showme.robotd.arm import drop_by_hand, place_by_arm

        try:
            placement = (place_by_arm if by == "arm" else drop_by_hand)(self.scene, column, piece)
        except ValueError as error:
            raise RobotError(str(error)) from error
        return None if placement.landed is None else int(placement.landed[0])

    def render(self, board: Board, game: str = "connect4") -> bytes:
        """The camera's picture of a board of any game played on Connect Four's board (its
        variants: lines, squares, Ls, columns) set up in the scene; a flat diagram for the
        games that have no board in front of Baxter."""
        if game != "connect4" and not on_connect4_board(game_spec(game)):
            spec = game_spec(game)
            return diagram_png(spec, require_valid(spec, board))
        from showme.robotd.synthesis import encode_png, render_board

        true_board = self.scene.true_board()
        try:
            return encode_png(render_board(self.scene, board))
        finally:
            self.scene.show(true_board)  # the real board stands as it stood

    def reset(self) -> None:
        self.scene.reset()


def load_backend(symbolic: bool, gui: bool = False) -> Robot:
    """The simulated Baxter when asked for and installed; the symbolic robot otherwise."""
    if symbolic:
        return SymbolicBackend()
    try:
        return PyBulletBackend.load(gui=gui)
    except ImportError as error:
        log.warning("robot library not installed (%s): running the SYMBOLIC robot", error)
        return SymbolicBackend()

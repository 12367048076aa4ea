"""What robotd offers the rest of showme, in one place: observe, place, render.

The Zenoh daemon of the wiring issue answers its queries by calling these methods and
nothing else; each returns plain values (boards of `showme.schema`, PNG bytes, frozen
records), never PyBullet handles. One scene per process: Baxter is loaded on first use.
"""

from __future__ import annotations

from dataclasses import dataclass

from showme.robotd.arm import Placement, drop_by_hand, place_by_arm
from showme.robotd.camera import capture, head_camera_pose
from showme.robotd.perception import BoardObservation, detect_board
from showme.robotd.scene import Scene, shared_scene
from showme.robotd.synthesis import diagram_image, encode_png, render_board
from showme.schema.board import Board


@dataclass(frozen=True)
class Observation:
    """The camera's picture of the table and the board read from it."""

    seen: BoardObservation
    png: bytes


class Robot:
    def __init__(self, scene: Scene | None = None) -> None:
        self._scene = scene

    @property
    def scene(self) -> Scene:
        if self._scene is None:
            self._scene = shared_scene()
        return self._scene

    def observe(self) -> Observation:
        """Look at the board with the head camera; NoBoardError if it cannot be seen."""
        image = capture(self.scene, head_camera_pose(self.scene))
        return Observation(seen=detect_board(image), png=encode_png(image))

    def place(self, column: int, piece: str, by: str = "arm") -> Placement:
        """Put a disc in a column, by Baxter's arm or by the teacher's hand."""
        if by not in ("arm", "hand"):
            raise ValueError(f"a disc is placed by 'arm' or 'hand', not {by!r}")
        drop = place_by_arm if by == "arm" else drop_by_hand
        return drop(self.scene, column, piece)

    def render(self, board: Board) -> bytes:
        """PNG of a hypothetical board, as the head camera would see it; the game stays."""
        return encode_png(render_board(self.scene, board))

    def diagram(self, board: Board) -> bytes:
        """PNG of the flat 2-D diagram of a board."""
        return encode_png(diagram_image(board))

    def true_board(self) -> Board:
        return self.scene.true_board()

    def reset(self) -> None:
        self.scene.reset()

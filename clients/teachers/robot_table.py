"""Games at robotd's board (`showme play --robot`): Baxter's arm places the robot's discs,
the teacher's hand the opponent's, and after every move the camera reads the board.

The move that counts is the one the camera saw: the one cell that changed since the last
reading, with the disc it shows there. Anything else (no change, two changes, a disc that
is not the mover's) stops the game with one line saying what the camera saw, because a
game on a board nobody can read is no game. Only Connect Four stands on robotd's table.
"""

from __future__ import annotations

from collections.abc import Sequence

from showme.schema.board import Board
from showme.schema.ports import Robot
from showme.service.play.position import NO_PIECE, Move, MoveRules


class BoardMismatch(RuntimeError):
    """The camera did not see the move that was made."""


class RobotTable:
    def __init__(self, robot: Robot, rules: MoveRules) -> None:
        if not rules.spec.gravity or rules.spec.cols != 7:
            raise ValueError("robotd's board is Connect Four")
        self.robot, self.rules = robot, rules
        self.seen: Board | None = None

    def setup(self, moves: Sequence[Move]) -> None:
        """A clear board, then the moves already played (a game taken up), by hand."""
        self.robot.reset()
        for cell, piece, _ in moves:
            self.robot.place(cell % self.rules.cols, self.rules.pieces[piece], by="hand")
        self.seen = self.robot.observe()
        placed = {cell: self.rules.pieces[piece] for cell, piece, _ in moves}
        if self.seen.tops() != placed:
            raise BoardMismatch(f"the camera saw {self.seen.tops()} after setting up {placed}")

    def carry_out(self, by: str, move: Move) -> Move:
        """Make the move on the real board and return it as the camera saw it."""
        assert self.seen is not None, "setup() first"
        cell, piece, _ = move
        code = self.rules.pieces[piece]
        self.robot.place(cell % self.rules.cols, code, by="arm" if by == "robot" else "hand")
        now = self.robot.observe()
        changed = [c for c in range(len(now.cells)) if now.cells[c] != self.seen.cells[c]]
        if len(changed) != 1 or len(now.cells[changed[0]]) != 1:
            raise BoardMismatch(
                f"after the {by}'s disc in column {cell % self.rules.cols} the camera saw "
                f"{len(changed)} cells change ({changed})"
            )
        self.seen = now
        seen_cell = changed[0]
        return seen_cell, self.rules.pieces.index(now.cells[seen_cell][-1]), NO_PIECE

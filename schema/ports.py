"""The two ports every process agrees on: a robot and a teacher.

They are protocols over the `schema` models, so that robotd's robots, dialogd's view of
robotd, the simulated teacher, the terminal teacher and any third-party teacher are the
same shape and can be swapped without reading each other's code.
"""

from __future__ import annotations

from typing import Protocol

from showme.schema.acts import TeacherAct
from showme.schema.board import Board
from showme.schema.wire import AskQuestion


class RobotUnavailable(RuntimeError):
    """No robot answered, or it failed: the session waits until one does."""


class Robot(Protocol):
    """The four verbs of a robot at the board. `source` names what its pictures and
    readings come from (`camera`, `symbolic`)."""

    source: str

    def observe(self) -> Board:
        """The board as the robot sees it now."""

    def place(self, column: int, piece: str, by: str = "hand") -> int | None:
        """Drop a piece in a column (by the teacher's hand or the robot's arm); the row
        it landed in, None when it did not land."""

    def render(self, board: Board, game: str = "connect4") -> bytes:
        """A PNG picture of a hypothetical board of `game`."""

    def reset(self) -> None:
        """Clear the board."""


class Teacher(Protocol):
    """Whoever answers the robot's questions. `answer` returns the teacher's act, or None
    to pause the session and leave; `notice` tells them of things around the dialog
    (dialogd or the robot going away and coming back)."""

    kind: str

    def answer(self, ask: AskQuestion) -> TeacherAct | None: ...

    def notice(self, text: str) -> None: ...

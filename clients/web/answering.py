"""A teacher's answer from the page, checked and made ready before dialogd hears it.

What can be told at once is told at once, in one line, before anything moves: an answer
that is no teacher act, a board no game allows, a win with no pieces marked. A
demonstration that dialogd will read with the camera is set up on the robot's board by
the teacher's hand first, as every teacher does (`clients/teachers/link.py`); a second try
at the same question clears the board before the discs go in again.
"""

from __future__ import annotations

from typing import Any

from pydantic import TypeAdapter, ValidationError

from showme.bus import Bus, BusError
from showme.clients.teachers.link import place_demonstration
from showme.schema.acts import Inform, TeacherAct
from showme.schema.board import Board, board_problems
from showme.schema.game import game_spec
from showme.schema.wire import AskQuestion

TEACHER_ACT: TypeAdapter[TeacherAct] = TypeAdapter(TeacherAct)


class Refused(ValueError):
    """A command the page sent that cannot be carried out: the message says why, in one line."""


def parse_answer(raw: Any) -> TeacherAct:
    try:
        return TEACHER_ACT.validate_python(raw)
    except ValidationError as error:
        raise Refused(f"not an answer: {error.errors()[0]['msg']}") from error


def check_demonstration(ask: AskQuestion, act: TeacherAct) -> None:
    """What the page can say at once, before any disc is dropped on the robot's board."""
    if not (isinstance(act, Inform) and act.demonstration):
        return
    demo = act.demonstration
    spec = game_spec(ask.game)
    problems = board_problems(spec, demo.board)
    if problems:
        raise Refused("not a legal board: " + "; ".join(problems))
    if not demo.pattern:
        raise Refused("mark the pieces that make the win, then press Done")
    if any(not demo.board.cells[c] for c in demo.pattern if 0 <= c < spec.cells):
        raise Refused("only pieces on the board can make the win")


def set_up_on_robot(bus: Bus, board: Board, question: str) -> None:
    """The teacher's hand drops the discs; robotd clears the board before the first disc
    of every set-up (`place_demonstration`), a second try at a question included."""
    try:
        place_demonstration(bus, board, question)
    except BusError as error:
        raise Refused(f"the robot could not set the board up: {error}") from error

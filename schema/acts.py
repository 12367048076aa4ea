"""The communicative acts of Table 5, robot side and teacher side.

A robot question names a set of concrete boards (`Question.boards`) and a claim about
them: `all` says "every one of these is a win for the player", `none` "none of them
is", `not_all` "at least one of them is not". The teacher affirms exactly when the claim
holds. That is all a teacher needs to answer, which is why one simulated teacher serves
every game and why a person can be shown exactly what is being asked.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field

from showme.schema.board import Board
from showme.schema.functions import Function

Claim = Literal["all", "none", "not_all"]
PatternSpec = tuple[tuple[int, str], ...]


class _Act(BaseModel):
    model_config = ConfigDict(frozen=True)


class Start(_Act):
    type: Literal["Start"] = "Start"

    def formal(self) -> str:
        return "Start()"


class Finish(_Act):
    type: Literal["Finish"] = "Finish"

    def formal(self) -> str:
        return "Finish()"


class RequestNewWinCondition(_Act):
    """Ask for a new win rule; `known` lists what the robot already recognises, so a
    cooperative teacher can show something new."""

    type: Literal["RequestNewWinCondition"] = "RequestNewWinCondition"
    known: tuple[PatternSpec, ...] = ()

    def formal(self) -> str:
        return "RequestNewWinCondition()"


class RequestOtherPlayer(_Act):
    type: Literal["RequestOtherPlayer"] = "RequestOtherPlayer"
    player: int = 1
    rule: int

    def formal(self) -> str:
        return "RequestOtherPlayer()"


class RequestInfo(_Act):
    type: Literal["RequestInfo"] = "RequestInfo"
    player: int = 1
    rule: int
    functions: tuple[Function, ...]
    win_value: bool | None = None
    visual: bool = False

    def formal(self) -> str:
        parts = [str(self.player), *(f.formal() for f in self.functions)]
        return f"RequestInfo({', '.join(parts)}, WinValue={self.win_value})"


RobotAct = Annotated[
    Start | Finish | RequestNewWinCondition | RequestOtherPlayer | RequestInfo,
    Field(discriminator="type"),
]


class Demonstration(BaseModel):
    """A board the teacher set up, and the cells they say make the win."""

    model_config = ConfigDict(frozen=True)

    board: Board
    pattern: tuple[int, ...]
    player: int = 1


class Inform(_Act):
    type: Literal["Inform"] = "Inform"
    value: bool | None = None
    demonstration: Demonstration | None = None

    def formal(self) -> str:
        return "Inform()"


class Affirm(_Act):
    type: Literal["Affirm"] = "Affirm"

    def formal(self) -> str:
        return "Affirm()"


class Negate(_Act):
    type: Literal["Negate"] = "Negate"

    def formal(self) -> str:
        return "Negate()"


class TeacherStart(_Act):
    type: Literal["TeacherStart"] = "TeacherStart"

    def formal(self) -> str:
        return "Start()"


class TeacherFinish(_Act):
    type: Literal["TeacherFinish"] = "TeacherFinish"

    def formal(self) -> str:
        return "Finish()"


TeacherAct = Annotated[
    TeacherStart | TeacherFinish | Inform | Affirm | Negate,
    Field(discriminator="type"),
]


class Question(BaseModel):
    """A robot act with what it denotes: the boards it is about and the claim made."""

    model_config = ConfigDict(frozen=True)

    act: RobotAct
    boards: tuple[Board, ...] = ()
    claim: Claim = "all"


def answer_value(act: TeacherStart | TeacherFinish | Inform | Affirm | Negate) -> bool | None:
    """The yes/no content of a teacher act, whatever form it took."""
    if isinstance(act, Affirm):
        return True
    if isinstance(act, Negate):
        return False
    if isinstance(act, Inform):
        return act.value
    return None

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
    """The robot greets the teacher; answered by `TeacherStart`."""

    type: Literal["Start"] = "Start"

    def formal(self) -> str:
        return "Start()"


class Finish(_Act):
    """The robot ends the session; answered by `TeacherFinish`."""

    type: Literal["Finish"] = "Finish"

    def formal(self) -> str:
        return "Finish()"


class RequestNewWinCondition(_Act):
    """Ask for a new win rule; `known` lists what the robot already recognises, so a
    cooperative teacher can show something new. Answered by `Inform` with a
    `demonstration`, or by `Negate` when there is no other way to win."""

    type: Literal["RequestNewWinCondition"] = "RequestNewWinCondition"
    known: tuple[PatternSpec, ...] = Field(
        default=(),
        description="patterns the robot already recognises, each a list of [cell, piece code]",
    )

    def formal(self) -> str:
        return "RequestNewWinCondition()"


class RequestOtherPlayer(_Act):
    """Does the rule win for the other player too? A yes/no question: `Affirm` or `Negate`."""

    type: Literal["RequestOtherPlayer"] = "RequestOtherPlayer"
    player: int = 1
    rule: int

    def formal(self) -> str:
        return "RequestOtherPlayer()"


class RequestInfo(_Act):
    """A yes/no question about rule `rule` under `functions` (Tables 2-4): answered by
    `Affirm` (yes) or `Negate` (no); `Question.boards` and `Question.claim` say exactly
    what is claimed. `visual`: asked about one board shown as a picture."""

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
    pattern: tuple[int, ...] = Field(
        description="the cells that make the win (cell = row * cols + col, row 0 at the bottom)"
    )
    player: int = Field(
        default=1, description="who wins: 1 (yellow, X, blue, first player) or 2 (the other)"
    )


class Inform(_Act):
    """The teacher shows a way to win (`demonstration`, the answer to
    RequestNewWinCondition); `value` true/false is a yes/no like Affirm/Negate."""

    type: Literal["Inform"] = "Inform"
    value: bool | None = None
    demonstration: Demonstration | None = None

    def formal(self) -> str:
        return "Inform()"


class Affirm(_Act):
    """Yes: the claim of the question holds."""

    type: Literal["Affirm"] = "Affirm"

    def formal(self) -> str:
        return "Affirm()"


class Negate(_Act):
    """No: the claim does not hold; to RequestNewWinCondition, there is no other way to win."""

    type: Literal["Negate"] = "Negate"

    def formal(self) -> str:
        return "Negate()"


class TeacherStart(_Act):
    """The teacher's answer to Start."""

    type: Literal["TeacherStart"] = "TeacherStart"

    def formal(self) -> str:
        return "Start()"


class TeacherFinish(_Act):
    """The teacher's answer to Finish."""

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
    boards: tuple[Board, ...] = Field(default=(), description="the boards the question is about")
    claim: Claim = Field(
        default="all",
        description="all: every board is a win for the player; none: none is; not_all: at "
        "least one is not. Affirm exactly when the claim holds",
    )
    sequences: tuple[tuple[tuple[int, str], ...], ...] = Field(
        default=(),
        description="a question about order: whole games, each its moves [cell, piece code] "
        "from the empty board, players alternating from the first, that place the pattern's "
        "pieces in different legal orders; the claim holds too only if every one reaches a "
        "win for the player at its last move and none before",
    )


class AnswerChoice(BaseModel):
    """One of the two answers to a yes/no question, as its words mean it.

    A person answers the sentence, not the claim: to "Does it matter in which order I put
    my discs?" a "no" says that every order wins, which affirms the claim "every one of
    these boards is a win". `says` is the whole answer in words ("No, any order ends in a
    win."), `affirms` whether choosing it affirms `Question.claim` (send `Affirm`, or
    `Inform(value=True)`), so a teacher client never has to work the polarity out itself."""

    model_config = ConfigDict(frozen=True)

    word: Literal["yes", "no"]
    says: str
    affirms: bool


def answer_value(act: TeacherStart | TeacherFinish | Inform | Affirm | Negate) -> bool | None:
    """The yes/no content of a teacher act, whatever form it took."""
    if isinstance(act, Affirm):
        return True
    if isinstance(act, Negate):
        return False
    if isinstance(act, Inform):
        return act.value
    return None

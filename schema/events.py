"""Domain events: everything that ever happened to a learner, in the past tense.

A learner (a robot's knowledge of one game) is the fold of its events; sessions are
intervals inside its stream. Each event carries `schema_version` so that an older
payload can be upcast on read and never rewritten.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from showme.schema.acts import Claim, Demonstration, RobotAct, TeacherAct
from showme.schema.keys import DEFAULT_IDENTITY


class _Event(BaseModel):
    model_config = ConfigDict(frozen=True)

    session_id: str
    schema_version: int = 1


class SessionStarted(_Event):
    type: Literal["SessionStarted"] = "SessionStarted"
    learner: str
    game: str
    policy: str
    seed: int
    params: dict[str, Any] = {}
    teacher: str = "sim"
    resumed_from: str | None = None
    owner: str = DEFAULT_IDENTITY
    """The identity that started the session; the learner belongs to whoever first taught it.
    A SessionStarted written before identities existed reads as the default identity's."""


class SpokenAct(BaseModel):
    """One side of a turn exchange: the act, its formal form and its words."""

    model_config = ConfigDict(frozen=True)

    act: RobotAct | TeacherAct
    formal: str
    nl: str


class TurnExchanged(_Event):
    """One question and its answer. `boards` are the boards the question showed, in the
    game's one-line notation (`showme.schema.notation`): compact, so long logs read fast."""

    type: Literal["TurnExchanged"] = "TurnExchanged"
    turn: int
    agent: SpokenAct
    teacher: SpokenAct
    boards: tuple[str, ...] = ()
    claim: Claim = "all"
    images: tuple[str, ...] = ()
    timings: dict[str, float] = {}
    observed_board: str | None = None
    """The board the robot's camera read when the teacher showed a demonstration (notation):
    an input of the decision like the answer itself, so replay re-derives the same rule."""


class DemonstrationObserved(_Event):
    type: Literal["DemonstrationObserved"] = "DemonstrationObserved"
    turn: int
    demonstration: Demonstration
    source: Literal["teacher", "camera"] = "teacher"


class RuleInitialized(_Event):
    type: Literal["RuleInitialized"] = "RuleInitialized"
    rule: int
    player: int
    pattern: tuple[tuple[int, str], ...]
    pivot: int


class BeliefValue(BaseModel):
    """One position of a belief vector: `p` its probability, `confidence` how much was heard."""

    model_config = ConfigDict(frozen=True)

    p: float = 0.0
    confidence: float = 0.0
    yes: int = 0
    no: int = 0


class BeliefUpdated(_Event):
    type: Literal["BeliefUpdated"] = "BeliefUpdated"
    turn: int
    rule: int
    component: str
    position: str
    before: BeliefValue
    after: BeliefValue


PauseCause = Literal["teacher", "robot", "teacher_gone"]


class SessionPaused(_Event):
    """`cause` says who must come back for the session to go on: the teacher resumes it,
    robotd's return resumes it, or the teacher's client reappearing does."""

    type: Literal["SessionPaused"] = "SessionPaused"
    reason: str
    cause: PauseCause = "teacher"


class SessionResumed(_Event):
    type: Literal["SessionResumed"] = "SessionResumed"
    reason: str


class SessionFinished(_Event):
    type: Literal["SessionFinished"] = "SessionFinished"
    reason: str


class Lesson(BaseModel):
    """What a game taught the robot it does not know: a win it claimed that the teacher
    denied, or a win of the opponent that it did not see. `cells` are the pattern's
    (the robot's claimed one, or the opponent's true line), `board` the board at the end
    in the game's notation; a learning turn asks about it."""

    model_config = ConfigDict(frozen=True)

    kind: Literal["denied_claim", "unseen_loss"]
    cells: tuple[int, ...]
    player: int
    board: str


class GameStarted(_Event):
    """A game of the robot against an opponent; `session_id` is the game's id, so a game
    is an interval of the learner's stream like a session."""

    type: Literal["GameStarted"] = "GameStarted"
    game: str
    index: int
    robot_player: int
    opponent: str
    depth: int
    seed: int


class MovePlayed(_Event):
    """One move as the referee's board took it (at robotd's board: as the camera saw it):
    `cell` -1 and `piece` None when nothing was placed (Quarto's opening hand-over).
    `claim`: the robot said this move won, and the teacher confirmed (True) or denied
    (False) it; None: nobody claimed anything."""

    type: Literal["MovePlayed"] = "MovePlayed"
    ply: int
    player: int
    by: Literal["robot", "opponent"]
    cell: int
    piece: str | None = None
    give: str | None = None
    claim: bool | None = None
    aimed: int | None = None
    """The cell the mover chose, when the camera saw the piece land elsewhere (`cell`)."""
    depth: int | None = Field(default=None, ge=1)
    """The plies the robot's search saw, when its time ran out before the game's depth
    (None: the game's depth): the move is the one a search of this depth makes."""


class GameEnded(_Event):
    type: Literal["GameEnded"] = "GameEnded"
    result: Literal["robot", "opponent", "draw"]
    reason: str
    lesson: Lesson | None = None


Event = Annotated[
    SessionStarted
    | TurnExchanged
    | DemonstrationObserved
    | RuleInitialized
    | BeliefUpdated
    | SessionPaused
    | SessionResumed
    | SessionFinished
    | GameStarted
    | MovePlayed
    | GameEnded,
    Field(discriminator="type"),
]

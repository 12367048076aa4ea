"""Wire messages: what the processes say to each other over Zenoh, as JSON.

Requests are named as orders (`StartSession`, `AnswerQuestion`, `Place`), replies and
notices as what they report. Every message is a frozen pydantic model tagged with its
`type` and `schema_version`, so a receiver validates before it acts: a payload that does
not parse gets an `ErrorReply` and changes nothing.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, TypeAdapter, ValidationError

from showme.schema.acts import AnswerChoice, Question, TeacherAct
from showme.schema.board import Board
from showme.schema.built import built
from showme.schema.events import Event, Lesson, MovePlayed
from showme.schema.keys import NAME_PATTERN

WIRE_VERSION = 1
SessionState = Literal["running", "paused", "finished", "new"]


Seed = Annotated[int, Field(ge=-(2**63), le=2**63 - 1)]
"""A seed is a 64-bit integer (a longer one only costs the draws' hashing time)."""


class _Wire(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    schema_version: int = Field(
        default=WIRE_VERSION, ge=1, le=WIRE_VERSION, description="the wire's version this speaks"
    )


# --- session commands (queryables of dialogd) -------------------------------------------


_NAME = f"^{NAME_PATTERN.pattern}$"

P_U_LEAST = 1e-6
"""The least confidence an answer may carry: below it an answer moves no belief a session
could see (the store's bench teaches with 5e-5 for streams that never converge), and the
smallest floats are subnormal."""


class SessionParams(BaseModel):
    """The knobs of one session, as `StartSession.params` carries them. `p_u` is the
    paper's confidence in each answer (eq. 2); `max_turns` caps the question exchanges;
    `noise` is what a simulated teacher was told (recorded, never read by the robot);
    `study`, `participant` and `condition` tag a study's session."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    p_u: float = Field(default=1.0, ge=P_U_LEAST, le=1.0)
    max_turns: int | None = Field(default=None, ge=1)
    noise: float = Field(default=0.0, ge=0.0, le=1.0)
    study: str | None = Field(default=None, pattern=_NAME)
    participant: str | None = Field(default=None, pattern=_NAME)
    condition: str | None = Field(default=None, pattern=_NAME)
    """A study's session records whose it is: the study's name, the participant's id and
    the condition they were assigned (docs/study.md); recorded, never read by the robot."""

    def as_params(self) -> dict[str, Any]:
        return self.model_dump(exclude_none=True, exclude_defaults=False)


class StartSession(_Wire):
    """Start teaching `learner` (sent to `showme/dialogd/<you>/start`); the reply is
    `SessionInfo`. A learner belongs to the identity that first taught it; a learner with
    an unfinished session has it superseded by this one, unless its last session was
    another study participant's (`params.participant`): that start is refused."""

    type: Literal["StartSession"] = "StartSession"
    learner: str = Field(description="whose knowledge: 1-64 of A-Z a-z 0-9 . _ -, first not . _ -")
    game: str = Field(default="connect4", description="a game's name (`showme games`)")
    policy: str = Field(
        default="best", description="best, semi-random, visual, scripted or learned"
    )
    seed: Seed = 0
    params: dict[str, Any] = Field(
        default={},
        description="SessionParams: p_u, max_turns, noise, study, participant, condition "
        "(at most 4 KiB)",
    )
    teacher: str = Field(default="sim", description="what kind of teacher (recorded, <= 64)")
    session_id: str | None = Field(
        default=None, description="the new session's id (a name); None: dialogd picks one"
    )


class ResumeSession(_Wire):
    """Go on with a paused session, or (no id) with the learner's latest unfinished one."""

    type: Literal["ResumeSession"] = "ResumeSession"
    session_id: str | None = None
    learner: str | None = None


class ListSessions(_Wire):
    type: Literal["ListSessions"] = "ListSessions"
    learner: str | None = None


class PauseSession(_Wire):
    type: Literal["PauseSession"] = "PauseSession"
    session_id: str
    reason: str = "the teacher paused"


class GetPending(_Wire):
    """The question a session waits on: a teacher that (re)attaches asks for it. Subscribe
    to `showme/session/<you>/<session>/*` first, then send GetPending, so as not to miss
    the first question (it may be published between the two)."""

    type: Literal["GetPending"] = "GetPending"
    session_id: str


class ReadStream(_Wire):
    type: Literal["ReadStream"] = "ReadStream"
    learner: str


class SessionInfo(_Wire):
    """A session as dialogd knows it; `turn` counts the exchanges so far, `reason` says why
    a session is paused or finished."""

    type: Literal["SessionInfo"] = "SessionInfo"
    session_id: str
    learner: str
    game: str
    policy: str
    status: SessionState
    turn: int = 0
    reason: str | None = None


class SessionList(_Wire):
    type: Literal["SessionList"] = "SessionList"
    sessions: tuple[SessionInfo, ...] = ()


class StreamEvents(_Wire):
    type: Literal["StreamEvents"] = "StreamEvents"
    learner: str
    events: tuple[Event, ...] = ()


# --- the dialog itself ------------------------------------------------------------------


class AskQuestion(_Wire):
    """One question to the teacher, published on `showme/session/<owner>/<session>/question`
    and returned by GetPending. Answer it with AnswerQuestion under its `correlation_id`.
    `robot_observes`: set the demonstration up on the robot's board (Place on
    `showme/dialogd/<you>/place`), then answer; the robot reads it with its camera. `answers`:
    for a yes/no question, the two answers as its words mean them, each saying whether it
    affirms the claim; show these to a person, never the bare claim."""

    type: Literal["AskQuestion"] = "AskQuestion"
    correlation_id: str
    session_id: str
    learner: str
    game: str
    turn: int
    question: Question
    formal: str
    nl: str
    answers: tuple[AnswerChoice, ...] = ()
    image_png_b64: str | None = None
    image_source: str | None = None
    robot_observes: bool = False


class AnswerQuestion(_Wire):
    """The teacher's answer (to `showme/dialogd/<you>/answer`): Start -> TeacherStart,
    Finish -> TeacherFinish, RequestNewWinCondition -> Inform with a demonstration (or
    Negate: no more), every other question yes/no as Affirm/Negate. The reply is
    AnswerAccepted (`duplicate` for an answer already applied) or an ErrorReply."""

    type: Literal["AnswerQuestion"] = "AnswerQuestion"
    correlation_id: str = Field(description="the AskQuestion's correlation id, <session>.<turn>")
    session_id: str
    answer: TeacherAct


class AnswerAccepted(_Wire):
    type: Literal["AnswerAccepted"] = "AnswerAccepted"
    correlation_id: str
    duplicate: bool = False
    status: SessionState = "running"


class PendingQuestion(_Wire):
    type: Literal["PendingQuestion"] = "PendingQuestion"
    session: SessionInfo
    question: AskQuestion | None = None


class SessionStatus(_Wire):
    """Published on a session's status key whenever it pauses, resumes or finishes."""

    type: Literal["SessionStatus"] = "SessionStatus"
    session_id: str
    status: SessionState
    reason: str


class CommittedEvent(_Wire):
    type: Literal["CommittedEvent"] = "CommittedEvent"
    learner: str
    session_id: str
    stream_version: int
    event: Event

    @classmethod
    def of(cls, learner: str, session_id: str, stream_version: int, event: Event) -> CommittedEvent:
        """An event the store has committed, as published: its values are valid already
        (the event was validated when it was made), so it is `built`, not validated once
        more; the engine publishes every event of every session."""
        fields = {
            "schema_version": WIRE_VERSION,
            "type": "CommittedEvent",
            "learner": learner,
            "session_id": session_id,
            "stream_version": stream_version,
            "event": event,
        }
        return built(cls, fields, {"learner", "session_id", "stream_version", "event"})


# --- games against the robot, hosted by dialogd -----------------------------------------


class StartGame(_Wire):
    """Play a game against `learner`'s robot (to `showme/dialogd/<you>/game-start`): the
    reply is `GameView`. The robot moves first in even games by the learner's count; a
    learner with a game in play has it taken up, not a new one started."""

    type: Literal["StartGame"] = "StartGame"
    learner: str
    game: str = Field(default="connect4", description="the game the learner learned")
    depth: int = Field(default=4, ge=1, le=12, description="plies the robot's search sees")
    seed: Seed = 0
    opponent: str = Field(default="terminal", description="who plays the robot (recorded, <= 64)")


class GetGame(_Wire):
    """The learner's game in play as dialogd has it (to `.../game`): a client that comes
    back, or whose dialogd restarted, goes on from here."""

    type: Literal["GetGame"] = "GetGame"
    learner: str


class PlayMove(_Wire):
    """The teacher's move at ply `ply` (to `.../game-move`): `cell` a cell index (a
    column's lowest free cell under gravity), `piece`/`give` piece codes where the game has
    a choice. `won`: the teacher says this move wins, with the winning `cells`; without
    them the robot offers the cells of the line it sees for a verdict, and where it sees
    none the move is refused (`bad_answer`) until they are named."""

    type: Literal["PlayMove"] = "PlayMove"
    learner: str
    ply: int = Field(ge=0)
    cell: int = Field(ge=-1, le=1024)
    piece: str | None = Field(default=None, max_length=16)
    give: str | None = Field(default=None, max_length=16)
    won: bool = False
    cells: tuple[int, ...] = Field(default=(), max_length=64)


class JudgeClaim(_Wire):
    """The teacher's verdict on the claim `GameView.question` asks about (to
    `.../game-judge`): True confirms the win, False denies it."""

    type: Literal["JudgeClaim"] = "JudgeClaim"
    learner: str
    ply: int = Field(ge=0)
    verdict: bool


GameWaits = Literal["move", "verdict", "over"]


class GameView(_Wire):
    """A game as dialogd hosts it. `waiting`: `move` for the teacher's move at `ply`,
    `verdict` for a JudgeClaim on `question` (about `pending`, the move not yet committed,
    and `claim_cells`), `over` once it ended (`result`, `reason`, `lesson`). `moves` are the
    committed ones."""

    type: Literal["GameView"] = "GameView"
    learner: str
    game_id: str
    game: str
    index: int
    robot_player: int
    depth: int
    moves: tuple[MovePlayed, ...] = ()
    ply: int = 0
    waiting: GameWaits = "move"
    pending: MovePlayed | None = None
    claim_cells: tuple[int, ...] = ()
    question: str = ""
    result: Literal["robot", "opponent", "draw"] | None = None
    reason: str = ""
    lesson: Lesson | None = None


ErrorCode = Literal[
    "malformed",
    "unknown_game",
    "unknown_policy",
    "session_exists",
    "learner_mismatch",
    "conflict",
    "forbidden",
    "bad_name",
    "bad_params",
    "too_large",
    "wrong_act",
    "unknown_session",
    "unknown_correlation",
    "bad_answer",
    "paused",
    "robot_unavailable",
    "robot_error",
    "finished",
    "no_game",
    "illegal_move",
    "out_of_turn",
    "busy",
    "bad_text",
    "internal",
]


class ErrorReply(_Wire):
    """A refused command: nothing was written. `code` is for programs, `message` one line
    for people (docs/wire.md lists the codes)."""

    type: Literal["ErrorReply"] = "ErrorReply"
    code: ErrorCode
    message: str


# --- robot services (queryables of robotd) ----------------------------------------------


class Observe(_Wire):
    type: Literal["Observe"] = "Observe"


class Place(_Wire):
    """Drop one disc in a column: by the teacher's hand, or by Baxter's arm."""

    type: Literal["Place"] = "Place"
    column: int
    piece: str
    by: Literal["hand", "arm"] = "hand"
    board_for: str | None = None
    """The set-up this disc belongs to (the question's correlation id and a token of the
    try): the first disc of a set-up robotd has not seen finds the board cleared, so no
    reset sits on the question's path."""


class Render(_Wire):
    type: Literal["Render"] = "Render"
    board: Board
    game: str = "connect4"


class Reset(_Wire):
    type: Literal["Reset"] = "Reset"


class Observed(_Wire):
    type: Literal["Observed"] = "Observed"
    board: Board
    source: str
    min_confidence: float = 1.0


class Placed(_Wire):
    type: Literal["Placed"] = "Placed"
    column: int
    piece: str
    row: int | None = None


class Rendered(_Wire):
    type: Literal["Rendered"] = "Rendered"
    png_b64: str
    source: str


class ResetDone(_Wire):
    type: Literal["ResetDone"] = "ResetDone"


Message = Annotated[
    StartSession
    | ResumeSession
    | ListSessions
    | PauseSession
    | GetPending
    | ReadStream
    | SessionInfo
    | SessionList
    | StreamEvents
    | AskQuestion
    | AnswerQuestion
    | AnswerAccepted
    | PendingQuestion
    | SessionStatus
    | CommittedEvent
    | ErrorReply
    | StartGame
    | GetGame
    | PlayMove
    | JudgeClaim
    | GameView
    | Observe
    | Place
    | Render
    | Reset
    | Observed
    | Placed
    | Rendered
    | ResetDone,
    Field(discriminator="type"),
]
MESSAGE: TypeAdapter[Message] = TypeAdapter(Message)


class WireError(ValueError):
    """A payload that is not a showme message, or not the one expected here."""


def encode(message: BaseModel) -> bytes:
    return message.model_dump_json().encode()


def _reasons(error: ValidationError) -> str:
    """Pydantic's reasons on one line, each `field: message` (a reply is one line)."""
    parts = []
    for item in error.errors(include_url=False):
        where = ".".join(str(p) for p in item["loc"]) or "payload"
        parts.append(f"{where}: {item['msg']}")
    return "; ".join(parts).replace("\n", " ")


def decode(payload: bytes) -> Message:
    """The message in `payload`; `WireError` with pydantic's reason when it is none."""
    try:
        message = MESSAGE.validate_json(payload)
    except ValidationError as error:
        raise WireError(f"not a showme message: {_reasons(error)}"[:400]) from error
    except ValueError as error:
        raise WireError(f"not a showme message: {error}"[:400].replace("\n", " ")) from error
    if message.schema_version > WIRE_VERSION:
        raise WireError(
            f"{message.type} schema_version {message.schema_version} is newer than "
            f"{WIRE_VERSION}: upgrade this process"
        )
    return message

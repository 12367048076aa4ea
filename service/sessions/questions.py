"""The question a session waits on, as it goes out on the wire.

The question itself is a pure function of the learner's state (`decide_next_question`);
what this module adds is the robot's part: a picture for a visual question, and whether
the robot reads the demonstration with its camera. A question's correlation id is
`<session>.<turn>`: it follows from the state, so a restarted dialogd asks the very same
question under the same id, and an answer to an earlier turn is known as already applied.
"""

from __future__ import annotations

import base64
import hashlib
from dataclasses import dataclass

from showme.schema.acts import Question, RequestNewWinCondition
from showme.schema.ports import Robot, RobotUnavailable
from showme.schema.wire import AskQuestion
from showme.service.dialog.manager import spoken_question
from showme.service.dialog.nl import choices
from showme.service.knowledge.learner import LearnerState

#: Games whose board stands in front of robotd's Baxter: their demonstrations are read by
#: the camera, and a session of them waits while no robot is there.
BOARD_GAMES = frozenset({"connect4"})


def correlation_id(session_id: str, turn: int) -> str:
    return f"{session_id}.{turn}"


def turn_of(correlation: str, session_id: str) -> int | None:
    """The turn a correlation id of this session names (None: not one of its ids)."""
    head, _, turn = correlation.rpartition(".")
    return int(turn) if head == session_id and turn.isdigit() else None


def image_digest(png_b64: str) -> str:
    return "sha256:" + hashlib.sha256(png_b64.encode()).hexdigest()[:16]


@dataclass(frozen=True)
class RobotView:
    """What the robot can do for a session's questions right now."""

    robot: Robot | None
    alive: bool

    def on_board(self, game: str) -> bool:
        """The robot physically holds this game's board (so the session needs it)."""
        return self.robot is not None and game in BOARD_GAMES


def ask_for(state: LearnerState, question: Question, view: RobotView) -> AskQuestion:
    """The wire question; `RobotUnavailable` when the session needs a robot that is away."""
    game = state.game
    if view.on_board(game) and not view.alive:
        raise RobotUnavailable("robotd is away")
    image, source = None, None
    if getattr(question.act, "visual", False) and question.boards and view.robot is not None:
        try:
            image = base64.b64encode(view.robot.render(question.boards[0], game)).decode()
            source = view.robot.source
        except RobotUnavailable:
            if view.on_board(game):
                raise
    session_id = state.session_id or ""
    spoken = spoken_question(state, question)
    return AskQuestion(
        correlation_id=correlation_id(session_id, state.turn),
        session_id=session_id,
        learner=state.learner,
        game=game,
        turn=state.turn,
        question=question,
        formal=spoken.formal,
        nl=spoken.nl,
        answers=choices(state.spec, question),
        image_png_b64=image,
        image_source=source,
        robot_observes=isinstance(question.act, RequestNewWinCondition) and view.on_board(game),
    )

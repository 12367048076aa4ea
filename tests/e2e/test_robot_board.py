"""The robot's board is lent to one teacher's demonstration at a time (real dialogd and
robotd, Zenoh loopback): a second teacher's disc is refused as `busy` while the first
one's demonstration waits to be read, instead of clearing it; once the robot has read it,
the board is the second teacher's. An answer is never read from discs another question
set up."""

from __future__ import annotations

from showme.bus import Bus, BusError, wait_alive
from showme.schema.acts import Demonstration, Inform, TeacherStart
from showme.schema.board import Board
from showme.schema.game import CONNECT4
from showme.schema.wire import (
    AnswerAccepted,
    AnswerQuestion,
    AskQuestion,
    GetPending,
    PendingQuestion,
    Place,
    Placed,
    SessionInfo,
    StartSession,
)
from tests.e2e.conftest import Processes, until

ROW = (0, 1, 2, 3)


def _asked(bus: Bus, session_id: str) -> AskQuestion | None:
    pending = GetPending(session_id=session_id)
    return bus.expect(bus.keys.dialogd("pending"), pending, PendingQuestion).question


def _demonstration_asked(bus: Bus, learner: str) -> AskQuestion:
    """A session of `learner` at its first question for a demonstration on the board."""
    info = bus.expect(bus.keys.dialogd("start"), StartSession(learner=learner), SessionInfo)
    start = until(lambda: _asked(bus, info.session_id))
    answer = AnswerQuestion(
        correlation_id=start.correlation_id, session_id=info.session_id, answer=TeacherStart()
    )
    bus.expect(bus.keys.dialogd("answer"), answer, AnswerAccepted)
    ask = until(lambda: _asked(bus, info.session_id))
    assert ask.robot_observes
    return ask


def _place(bus: Bus, ask: AskQuestion, column: int, token: str) -> Placed:
    disc = Place(column=column, piece="Y", board_for=f"{ask.correlation_id}#{token}")
    return bus.expect(bus.keys.dialogd("place"), disc, Placed)


def test_a_second_teacher_cannot_clear_the_first_ones_demonstration(
    procs: Processes, client: Bus
) -> None:
    procs.dialogd()
    procs.robotd()
    assert wait_alive(client, client.keys.alive("robotd"), 20)
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    first = _demonstration_asked(client, "first")
    second = _demonstration_asked(client, "second")
    for column in ROW:
        assert _place(client, first, column, "a").row == 0
    try:
        _place(client, second, 6, "b")
        raise AssertionError("another teacher's disc was placed on a demonstration")
    except BusError as error:
        assert error.reply is not None and error.reply.code == "busy", error
    try:  # nor may anyone move the arm, or place for a question that wants no board
        client.expect(client.keys.dialogd("place"), Place(column=5, piece="Y", by="arm"), Placed)
        raise AssertionError("a teacher moved the robot's arm")
    except BusError as error:
        assert error.reply is not None and error.reply.code == "forbidden", error
    board = Board.from_pieces(CONNECT4, [(c, "Y") for c in ROW])
    shown = Inform(demonstration=Demonstration(board=board, pattern=ROW, player=1))
    answer = AnswerQuestion(
        correlation_id=first.correlation_id, session_id=first.session_id, answer=shown
    )
    unplaced = AnswerQuestion(
        correlation_id=second.correlation_id, session_id=second.session_id, answer=shown
    )
    assert _refused(client, unplaced) == "busy"  # the first one's discs are not the second's
    client.expect(client.keys.dialogd("answer"), answer, AnswerAccepted)  # read as placed
    assert _refused(client, unplaced) == "bad_answer"  # read, but still not the second's
    assert _place(client, second, 6, "b").row == 0  # read: the board is the next one's
    for column in ROW:
        assert _place(client, second, column, "c").row == 0
    client.expect(client.keys.dialogd("answer"), unplaced, AnswerAccepted)  # placed now


def _refused(bus: Bus, answer: AnswerQuestion) -> str:
    try:
        bus.request(bus.keys.dialogd("answer"), answer)
    except BusError as error:
        assert error.reply is not None, error
        return error.reply.code
    raise AssertionError("an answer was read from discs another question set up")

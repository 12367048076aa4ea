"""A placed board, and a committed event as the engine publishes it, are the same values
validated ones are: equal, hashed alike, frozen, dumped alike."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from showme.schema.board import Board
from showme.schema.game import CONNECT4, game_spec


def test_a_placed_board_is_the_board_validation_would_build() -> None:
    board = Board.empty(CONNECT4).place(3, "Y").place(10, "R")
    validated = Board.model_validate(board.model_dump())
    assert board == validated and hash(board) == hash(validated)
    assert board.model_dump_json() == validated.model_dump_json()
    assert board.model_fields_set == validated.model_fields_set
    assert board.top(10) == "R" and board.piece_count() == {"Y": 1, "R": 1}
    with pytest.raises(ValidationError):
        board.cells = ()  # type: ignore[misc]


def test_placing_on_a_stacking_game_keeps_the_stack_in_order() -> None:
    spec = game_spec("gobblet")
    piece_small, piece_big = sorted(code for code, _ in spec.supply)[:2]
    board = Board.empty(spec).place(0, piece_small).place(0, piece_big)
    assert board.cells[0] == (piece_small, piece_big)
    assert Board.model_validate_json(board.model_dump_json()) == board


def test_a_published_event_is_the_event_validation_would_build() -> None:
    from showme.schema.events import SessionFinished
    from showme.schema.wire import CommittedEvent

    event = SessionFinished(session_id="s-1", reason="no question left")
    published = CommittedEvent.of("robot", "s-1", 7, event)
    validated = CommittedEvent(learner="robot", session_id="s-1", stream_version=7, event=event)
    assert published == validated and hash(published) == hash(validated)
    assert published.model_dump_json() == validated.model_dump_json()
    assert repr(published) == repr(validated)
    assert published.model_fields_set == validated.model_fields_set
    assert list(published.__dict__) == list(CommittedEvent.model_fields)
    with pytest.raises(ValidationError):
        published.learner = "other"  # type: ignore[misc]

"""The robot's questions name what moves and whose pieces they are, in every game: "my
four discs", never "it"; "one of the other player's discs", never "one of your discs"
(the person is not the other player); "1 board", never "board(s)"."""

from __future__ import annotations

import re

import pytest

from showme.clients.simulated.sessions import run_session
from showme.schema.game import builtin_games, game_spec

NUMBERS = {"two": 2, "three": 3, "four": 4, "five": 5}
SMALL = [g for g in builtin_games() if g != "gomoku"]


@pytest.mark.parametrize("game", SMALL)
def test_every_question_names_what_it_is_about(game: str) -> None:
    spec = game_spec(game)
    result = run_session(game, "best", 0)
    sizes = {rule.id: len(rule.base.pieces) for rule in result.state.rules}
    asked = 0
    for event in result.events:
        turn = getattr(event, "agent", None)
        if turn is None or turn.act.type not in ("RequestInfo", "RequestOtherPlayer"):
            continue
        words = turn.nl
        asked += 1
        assert not re.search(r"\bit (to|by|one|two)\b|\bmove it\b|\bturn it\b", words), words
        assert "one of your" not in words and "(s)" not in words, words
        for number, piece in re.findall(rf"my (\w+) ({spec.piece_word}s?)\b", words):
            if number in NUMBERS:
                assert NUMBERS[number] == sizes[turn.act.rule], words
                assert piece.endswith("s"), words
    assert asked

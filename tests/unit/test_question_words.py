"""The robot's questions name what moves and whose pieces they are, in every game: "my
four discs", never "it"; "one of the other player's discs", never "one of your discs"
(the person is not the other player); "1 board", never "board(s)"."""

from __future__ import annotations

import itertools
import re

import pytest

from showme.clients.evaluation.sessions import run_session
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


def test_asked_again_after_no_other_way_the_robot_says_so_and_why() -> None:
    """connect4-straight: a rule that may not turn makes the first "no other way to win"
    worth hearing twice; the second asking says that it asks again, and why."""
    result = run_session("connect4-straight", "best", 0)
    asks = [
        e
        for e in result.events
        if getattr(e, "agent", None) is not None and e.agent.act.type == "RequestNewWinCondition"
    ]
    again = [b for a, b in itertools.pairwise(asks) if a.teacher.act.type == "Negate"]
    assert again
    for exchange in again:
        assert "You said there is no other way to win, but " in exchange.agent.nl
        assert "once more" in exchange.agent.nl


def test_a_rule_of_the_second_player_is_theirs_in_the_words() -> None:
    """A red four shown at the terminal is red's rule: its questions say "red's four
    discs" and "does red still win", never "my" or "I win"."""
    from showme.schema.acts import RequestInfo, RequestOtherPlayer
    from showme.schema.functions import Permute, RemovePiece, Rotate, Translate, WinProperty
    from showme.service.dialog.nl import sentence

    spec = game_spec("connect4")
    acts = [
        RequestInfo(player=2, rule=1, functions=(f,))
        for f in (Permute(), Translate(), Translate(offset=(1, 0)), RemovePiece(), Rotate())
    ]
    acts += [RequestInfo(player=2, rule=1, functions=(WinProperty(feature="quantity"),))]
    acts += [RequestOtherPlayer(player=2, rule=1)]
    for act in acts:
        words = sentence(spec, act, 4)
        assert words is not None
        assert not re.search(r"\bmy\b|\bI (still )?(win|need)|\bdo I\b", words.text), words.text
        assert "red" in words.text, words.text

"""A search cut short by time plays the move of the deepest depth it finished, and a search
of that depth alone plays it again: what lets a timed move replay exactly."""

from __future__ import annotations

import pytest

from showme.clients.referee.reference import reference_predicate
from showme.schema.game import game_spec
from showme.service.knowledge.draws import SeededDraws
from showme.service.play.position import MoveRules
from showme.service.play.search import Search


@pytest.mark.parametrize("budget", [1, 3_000, 20_000, pytest.param(60_000, marks=pytest.mark.slow)])
def test_a_cut_search_plays_what_its_finished_depth_plays(budget: int) -> None:
    rules = MoveRules(game_spec("connect4"))
    truth = reference_predicate(rules.spec)
    pos = rules.initial()
    for column in (3, 3, 2):
        pos = rules.play(pos, next(m for m in rules.moves(pos) if m[0] % 7 == column))
    timed = Search(rules, truth, 12)
    move = timed.choose(pos, SeededDraws(7), lambda: timed.stats.nodes >= budget)
    assert timed.stats.cut
    assert 1 <= timed.stats.depth < 12
    again = Search(rules, truth, timed.stats.depth)
    assert again.choose(pos, SeededDraws(7)) == move
    assert not again.stats.cut


def test_a_search_with_time_left_is_not_cut() -> None:
    rules = MoveRules(game_spec("tictactoe"))
    search = Search(rules, reference_predicate(rules.spec), 4)
    plain = Search(rules, reference_predicate(rules.spec), 4).choose(
        rules.initial(), SeededDraws(1)
    )
    assert search.choose(rules.initial(), SeededDraws(1), lambda: False) == plain
    assert not search.stats.cut
    assert search.stats.depth == 4


def test_the_first_depth_always_finishes() -> None:
    rules = MoveRules(game_spec("connect4"))
    search = Search(rules, reference_predicate(rules.spec), 6)
    move = search.choose(rules.initial(), SeededDraws(3), lambda: True)
    assert search.stats.cut and search.stats.depth == 1
    assert move in rules.moves(rules.initial())

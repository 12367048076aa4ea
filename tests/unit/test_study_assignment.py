"""Assignment of participants to conditions and game orders: balanced by count, written
apart from the code that draws it (every count below is of the plans themselves)."""

from __future__ import annotations

from collections import Counter
from itertools import pairwise, permutations

import pytest

from showme.clients.study.assignment import (
    balanced_orders,
    counterbalanced,
    participant_ids,
    randomised,
)

CONDITIONS = ("best", "random", "visual")


@pytest.mark.parametrize("n", range(1, 8))
def test_a_balanced_latin_square_balances_positions_and_what_follows_what(n: int) -> None:
    rows = balanced_orders(n)
    assert all(sorted(row) == list(range(n)) for row in rows)
    for position in range(n):
        assert len(Counter(row[position] for row in rows).values()) == n
        assert len(set(Counter(row[position] for row in rows).values())) == 1
    follows = Counter(pair for row in rows for pair in pairwise(row))
    if n > 1:
        assert set(follows) == set(permutations(range(n), 2))  # every ordered pair...
        assert len(set(follows.values())) == 1  # ... equally often


@pytest.mark.parametrize("games", [("connect4",), ("connect4", "tictactoe"), ("a", "b", "c")])
def test_a_full_counterbalanced_rotation_meets_every_game_in_every_place_in_every_condition(
    games: tuple[str, ...],
) -> None:
    rotation = len(CONDITIONS) * len(balanced_orders(len(games)))
    plans = counterbalanced(2 * rotation, CONDITIONS, games)
    assert [p.participant for p in plans] == list(participant_ids(2 * rotation))
    assert set(Counter(p.condition for p in plans).values()) == {2 * rotation // 3}
    cells = Counter((p.condition, place, game) for p in plans for place, game in enumerate(p.games))
    assert len(cells) == len(CONDITIONS) * len(games) ** 2
    assert len(set(cells.values())) == 1
    assert all(sorted(p.games) == sorted(games) for p in plans)


def test_counterbalanced_is_the_same_plan_every_time_and_for_every_prefix() -> None:
    assert counterbalanced(10, CONDITIONS, ("x", "y")) == counterbalanced(
        10, CONDITIONS, ("x", "y")
    )
    assert counterbalanced(10, CONDITIONS, ("x", "y"))[:4] == counterbalanced(
        4, CONDITIONS, ("x", "y")
    )


def test_random_assignment_is_seeded_and_keeps_groups_within_one() -> None:
    games = ("connect4", "tictactoe", "quarto")
    first = randomised(20, CONDITIONS, games, seed=5)
    assert first == randomised(20, CONDITIONS, games, seed=5)
    assert first != randomised(20, CONDITIONS, games, seed=6)
    sizes = Counter(p.condition for p in first)
    assert set(sizes) == set(CONDITIONS) and max(sizes.values()) - min(sizes.values()) <= 1
    assert all(sorted(p.games) == sorted(games) for p in first)
    assert len({p.games for p in first}) > 1  # the orders are drawn, not one for everybody


def test_participant_ids_sort_as_they_are_numbered_and_name_distinct_learners() -> None:
    ids = participant_ids(120)
    assert ids[0] == "p001" and ids[-1] == "p120" and sorted(ids) == list(ids)
    plans = counterbalanced(12, CONDITIONS, ("x", "y"))
    learners = [p.learner("pilot", i) for p in plans for i in range(2)]
    assert len(set(learners)) == len(learners) and learners[0] == "pilot-p01-1"

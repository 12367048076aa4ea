"""Game files a user writes for the first time, from docs/games.md alone (a plus sign, a T
turned any way, three with gaps in a row: `tests/data/user_games/`), are learned to
exactly their true patterns by `best` with the simulated teacher; the yes-sayer, told
that the gapped row turns into a gapped diagonal, recognises what does not win."""

from pathlib import Path

import pytest

from showme.clients.evaluation.evaluate import evaluate
from showme.clients.simulated.rules import game_lines
from showme.schema.game import game_spec

GAMES = Path(__file__).resolve().parents[1] / "data" / "user_games"

#: Placements by hand: a plus (3x3) on 6x6 in 4 x 4 places; a T in 4 turns, two of 2x3
#: (5 x 5 places on 6x7) and two of 3x2 (4 x 6); X . X . X in 5 rows, 3 places each.
PLACES = {"plus": 16, "tee": 2 * 25 + 2 * 24, "gaps": 5 * 3}


@pytest.mark.parametrize("name", sorted(PLACES))
def test_a_users_game_is_learned_to_exactly_its_true_patterns(name: str) -> None:
    path = str(GAMES / f"{name}.toml")
    assert len(game_lines(game_spec(path))) == PLACES[name]
    sim = evaluate(path, "best", 3, seed=1)
    assert sim["coverage_mean"] == 1.0 and sim["precision_mean"] == 1.0
    assert sim["full_knowledge_rate"] == 1.0


def test_the_yes_sayer_turns_the_gapped_row() -> None:
    yes = evaluate(str(GAMES / "gaps.toml"), "best", 1, seed=1, teacher="yes")
    assert yes["precision_mean"] < 1.0

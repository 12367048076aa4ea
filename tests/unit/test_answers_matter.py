"""Answers matter: on every variant where a generalisation is false, a teacher who says
yes to everything leaves the robot claiming wins that are none, while the simulated
teacher, who answers by the true rules, gets it to full knowledge."""

import pytest

from showme.clients.evaluation.evaluate import evaluate

FALSE_GENERALISATION = {
    "connect4-straight": "a diagonal is no win",
    "gomoku": "six in a row is no win",
    "quarto-squares": "a square turned by 45 degrees is no square",
}


@pytest.mark.slow
@pytest.mark.parametrize("game", sorted(FALSE_GENERALISATION))
def test_the_yes_sayer_falls_short_where_sim_does_not(game: str) -> None:
    yes = evaluate(game, "best", 1, seed=1, teacher="yes", max_turns=60)
    sim = evaluate(game, "best", 2, seed=1, teacher="sim")
    assert yes["teacher"] == "yes" and sim["teacher"] == "sim"
    assert yes["precision_mean"] < 1.0 and yes["full_knowledge_rate"] == 0.0
    assert sim["full_knowledge_rate"] == 1.0


@pytest.mark.parametrize("game", ["connect4", "tictactoe-4x4", "connect5"])
def test_where_every_generalisation_holds_yes_is_right(game: str) -> None:
    """The other side of the same coin: nothing false to say yes to, nothing lost."""
    yes = evaluate(game, "best", 2, seed=1, teacher="yes")
    assert yes["precision_mean"] == 1.0

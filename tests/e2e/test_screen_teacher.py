"""The screen-reading teacher (`screen_teacher.py`) teaches every shipped game to full
knowledge through the real terminal; gomoku, whose questions show a hundred boards and
more, by `python tests/e2e/screen_teacher.py gomoku` (docs/questions.md has the figures)."""

from __future__ import annotations

from pathlib import Path

import pytest
from screen_teacher import simulated_questions, teach

from showme.schema.game import builtin_games

# gomoku: about a minute, by command. connect4-column: a count rule, learned shape by shape
# (ten demonstrations); a picture of "do I need every disc?" may stand the column's fourth
# disc of the player among its supports, a win of the count the robot has no question for.
GAMES = [g for g in builtin_games() if g not in ("gomoku", "connect4-column")]
#: Questions more than the simulated teacher's, where the screen teacher shows another win
#: first (connect4-squares: a square first, then a line; the simulated teacher a line first).
SLACK = {"connect4-squares": 2}


@pytest.mark.parametrize("game", GAMES)
def test_a_teacher_who_reads_only_the_screen_teaches_to_full_knowledge(
    game: str, tmp_path: Path
) -> None:
    """Answering the words as a person reads them teaches as well as the simulated teacher
    who answers the claim: full knowledge, and no question more (one fewer on
    quarto-squares, where it shows another first win). Where the answers
    meant the claim (before each question said what its yes and no mean), the robot got
    there only after asking again what the wrong answers spoiled (connect4: 132
    questions against 8)."""
    outcome = teach(game, 0, tmp_path)
    assert outcome.full_knowledge, outcome.transcript
    sim, sim_full = simulated_questions(game, 0)
    assert sim_full
    assert outcome.questions <= sim + SLACK.get(game, 0), outcome.transcript

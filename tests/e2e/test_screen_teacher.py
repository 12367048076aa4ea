"""The screen-reading teacher (`screen_teacher.py`) teaches every shipped game to full
knowledge through the real terminal; gomoku, whose questions show a hundred boards and
more, by `python tests/e2e/screen_teacher.py gomoku` (docs/questions.md has the figures)."""

from __future__ import annotations

from pathlib import Path

import pytest
from screen_teacher import simulated_questions, teach

from showme.schema.game import builtin_games

GAMES = [g for g in builtin_games() if g != "gomoku"]  # gomoku: about a minute, by command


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
    assert outcome.questions <= sim, outcome.transcript

"""The screen-reading teacher (`screen_teacher.py`) teaches the small shipped games to full
knowledge through the real terminal; the large ones (quarto, quarto-squares, gomoku) take
minutes each and run by `python tests/e2e/screen_teacher.py` (docs/questions.md)."""

from __future__ import annotations

from pathlib import Path

import pytest
from screen_teacher import simulated_questions, teach

SMALL = ["tictactoe", "connect4", "gobblet", "connect4-straight", "tictactoe-4x4-straight"]


@pytest.mark.parametrize("game", SMALL)
def test_a_teacher_who_reads_only_the_screen_teaches_to_full_knowledge(
    game: str, tmp_path: Path
) -> None:
    """Answering the words as a person reads them teaches as well as the simulated teacher
    who answers the claim: full knowledge, and not one question more. Where the answers
    meant the claim (before each question said what its yes and no mean), the robot got
    there only after asking again what the wrong answers spoiled (connect4: 132
    questions against 8)."""
    outcome = teach(game, 0, tmp_path)
    assert outcome.full_knowledge, outcome.transcript
    sim, sim_full = simulated_questions(game, 0)
    assert sim_full
    assert outcome.questions == sim, outcome.transcript

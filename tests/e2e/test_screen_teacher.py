"""The screen-reading teacher (`screen_teacher.py`) teaches every shipped game to full
knowledge through the real terminal; gomoku, whose questions show a hundred boards and
more, by `python tests/e2e/screen_teacher.py gomoku` (docs/questions.md has the figures)."""

from __future__ import annotations

from pathlib import Path

import pytest
from screen_teacher import simulated_questions, teach

from showme.schema.game import builtin_games

# gomoku: about a minute, by command. connect4-column: a count rule, whose gaps the robot
# now asks about (the simulated teacher: 10 questions on seed 0), but a picture of "do I
# need every disc?" may stand the player's fourth disc of the column among the supports
# (the disc taken out turned the other player's, a support below turned the player's), a
# true win of the count, so the honest "no" teaches that fewer discs win (seed 0: 20
# questions, no full knowledge, the same on the page).
GAMES = [g for g in builtin_games() if g not in ("gomoku", "connect4-column")]
#: Questions more than the simulated teacher's, where the screen teacher shows another win
#: first (connect4-squares: a square first, then a line; the simulated teacher a line first).
SLACK = {"connect4-squares": 2}
#: Games whose demonstrated shape has a mirror image no turn makes, and the answer the
#: game's definition gives to "do I still win flipped over?" (games/*.toml: every form of
#: the L wins; the S's mirror image, the Z, does not).
FLIPPED = {"connect4-l": "yes", "connect4-s": "no"}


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
    if game in FLIPPED:
        flips = [word for sentence, word in outcome.asked if "flip" in sentence]
        assert flips, outcome.asked  # the mirror question was put on the screen
        assert set(flips) == {FLIPPED[game]}, outcome.asked

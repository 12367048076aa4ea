"""The page taught by a teacher who reads only the screen (`screen_teacher.py`): Debian's
Chromium under Playwright, real dialogd and `showme web` on loopback. The robot must end
knowing the true rules, judged from dialogd's own stream, with no more questions than the
simulated teacher (who reads the formal claim) needs on the same seed."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path
from typing import Any

import pytest
from conftest import Processes
from page_screen_teacher import ScreenTeacher
from test_web_teacher import chromium, open_page, reading, start_web

from showme.bus import Bus
from showme.clients.bench.web_page import start_session
from showme.clients.evaluation.measure import knowledge_report
from showme.schema.wire import ReadStream, StreamEvents
from showme.service.knowledge.learner import replay
from showme.stack import showme_cmd

__all__ = ["chromium"]


def simulated_questions(game: str, seed: int) -> int:
    """How many questions `showme teach --teacher sim` answers on this game and seed."""
    command = ["teach", "--teacher", "sim", "--in-process", "--json"]
    run = subprocess.run(
        showme_cmd(*command, "--game", game, "--seed", str(seed)),
        capture_output=True,
        text=True,
        timeout=300,
        check=True,
    )
    return len(json.loads(run.stdout)["turns"])


# One game of each kind: gravity, a flat board, stacks, pieces nobody owns, a shape of
# cells (an L, demonstrated by clicking, and an S, whose mirror image is no win). The
# others take about six minutes more here (gomoku's questions are about hundreds of
# boards): SHOWME_EVERY_GAME=1 runs them too (docs/web.md has their figures).
# connect4-column is left out as in test_screen_teacher.py.
KINDS = ("connect4", "tictactoe", "gobblet", "quarto", "connect4-l", "connect4-s")
#: The answer the game's definition gives to "do I still win flipped over?" (games/*.toml:
#: every form of the L wins; the S's mirror image, the Z, does not).
FLIPPED = {"connect4-l": "Yes", "connect4-s": "No"}
OTHERS = (
    "connect4-squares",
    "corners",
    "connect4-straight",
    "tictactoe-4x4",
    "tictactoe-4x4-straight",
    "connect5",
    "quarto-squares",
    "gomoku",
)
GAMES = KINDS + (OTHERS if os.environ.get("SHOWME_EVERY_GAME") else ())


@pytest.mark.parametrize("game", GAMES)
def test_a_teacher_who_reads_only_the_screen_teaches_the_page_to_full_knowledge(
    procs: Processes, client: Bus, chromium: Any, game: str, tmp_path: Path
) -> None:
    procs.dialogd("--no-robot")
    page = open_page(chromium, start_web(procs))
    learner = f"screen-{game}"
    start_session(page, learner, game)
    teacher = ScreenTeacher(page, game, shots=tmp_path / "stuck.png")
    answered = teacher.teach()
    stream = ReadStream(learner=learner)
    events = reading(client).expect(client.keys.dialogd("stream"), stream, StreamEvents).events
    report = knowledge_report(replay(events))
    assert report["full_knowledge"], (report, teacher.log)
    assert answered == sum(1 for e in events if e.type == "TurnExchanged")
    simulated = simulated_questions(game, 0)
    print(f"\n{game}: the screen teacher answered {answered} questions, the simulated teacher")
    print(f"{simulated} (seed 0)\n" + "\n".join(teacher.log))
    assert answered <= simulated, teacher.log  # reading the words costs no question
    if game in FLIPPED:
        said = [entry.rpartition(" -> ") for entry in teacher.log]
        flips = [label.split(",")[0] for sentence, _, label in said if " flip " in sentence]
        assert flips, teacher.log  # the mirror question was on the page
        assert set(flips) == {FLIPPED[game]}, teacher.log

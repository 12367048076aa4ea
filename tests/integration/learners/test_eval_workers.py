"""`showme eval --workers N` gives what one worker gives, seed for seed.

The sessions run in real worker processes (a fork server's children); the per-episode
records they send back, and the learners the play is scored on, must equal the run in
this process, in the same order.
"""

from __future__ import annotations

import json

import pytest

from showme.clients.cli import main
from showme.clients.evaluation.evaluate import evaluate


@pytest.mark.slow
@pytest.mark.parametrize(("game", "episodes"), [("connect4", 6), ("quarto", 3)])
def test_two_workers_give_the_one_worker_records(game: str, episodes: int) -> None:
    alone = evaluate(game, "best", episodes, seed=11, noise=0.1, workers=1)
    shared = evaluate(game, "best", episodes, seed=11, noise=0.1, workers=2)
    assert [e["seed"] for e in shared["per_episode"]] == list(range(11, 11 + episodes))
    assert json.dumps(shared["per_episode"]) == json.dumps(alone["per_episode"])
    timings = ("sessions_per_s", "decide_ms_median", "workers")
    assert {k: v for k, v in shared.items() if k not in timings} == {
        k: v for k, v in alone.items() if k not in timings
    }


def test_the_play_scores_the_learners_the_workers_taught() -> None:
    alone = evaluate("tictactoe", "best", 2, seed=3, play=2, play_depth=1, workers=1)
    shared = evaluate("tictactoe", "best", 2, seed=3, play=2, play_depth=1, workers=2)
    assert shared["play_score"] == alone["play_score"]


def test_a_worker_count_below_one_is_refused(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stop:
        main(["eval", "--episodes", "1", "--workers", "0"])
    assert stop.value.code == 2
    assert "'0' is not a number of workers (1 or more)" in capsys.readouterr().err

"""`showme play` refuses bad requests in one line (exit 2)."""

from __future__ import annotations

import pytest

from showme.clients.cli import main


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["--opponent", "grandmaster"], "unknown opponent 'grandmaster'"),
        (["--games", "0"], "--games and --depth must be at least 1"),
        (["--depth", "0"], "--games and --depth must be at least 1"),
        (["--game", "tictactoe", "--policy", "scripted"], "the paper's Connect Four dialog"),
    ],
)
def test_a_bad_play_request_is_one_line(
    argv: list[str], needle: str, capsys: pytest.CaptureFixture[str]
) -> None:
    args = ["play", "--policy", "best", "--opponent", "random", *argv]
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert needle in err and len(err.splitlines()) == 1


def test_no_knowledge_named_is_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["play", "--opponent", "random"]) == 2
    assert "--learner NAME, or --policy P" in capsys.readouterr().err

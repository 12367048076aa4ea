"""`showme play --learner`: a learner taught into a real SQLite file plays from its events."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from showme.clients.cli import main


@pytest.mark.slow
def test_a_stored_learner_plays_and_a_missing_one_is_named(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    db = str(tmp_path / "learners.db")
    teach = ["teach", "--in-process", "--game", "tictactoe", "--learner", "ada", "--db", db]
    assert main([*teach, "--json"]) == 0
    capsys.readouterr()
    play = ["play", "--game", "tictactoe", "--db", db, "--games", "2", "--depth", "2", "--json"]
    assert main([*play, "--learner", "ada", "--opponent", "learner:ada"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["games"] == 2 and out["illegal_moves"] == 0
    assert main([*play, "--learner", "bob"]) == 2
    assert "no learner 'bob'" in capsys.readouterr().err
    assert main([*play[:2], "connect4", *play[3:], "--learner", "ada"]) == 2
    assert "learned tictactoe, not connect4" in capsys.readouterr().err

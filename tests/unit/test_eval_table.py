"""`eval`'s table fits 100 columns with every policy and the play score, its headers whole
(no `covera…`), and says below it what each short header means."""

import pytest

from showme.clients.cli.main import main


def test_the_eval_table_fits_100_columns(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setenv("COLUMNS", "100")
    argv = ["eval", "--game", "tictactoe", "--policy", "all", "--episodes", "1", "--play", "1"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "…" not in out
    assert all(len(line) <= 100 for line in out.splitlines())
    header = next(line for line in out.splitlines() if "policy" in line and "coverage" in line)
    for word in ("turns", "max", "coverage", "precision", "full", "sess/s", "decide ms", "play"):
        assert word in header
    assert "semi-random" in out
    legend = " ".join(out.split())
    assert "full: share of sessions in full knowledge" in legend and "play_score" in legend

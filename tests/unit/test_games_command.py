"""`showme games FILE` checks a game file of one's own and describes it: its board, its
pieces and how many winning patterns its rules define, counted here by hand."""

import json
import re
from pathlib import Path

from showme.clients.cli.main import main

README = Path(__file__).resolve().parents[2] / "README.md"


def _four(tmp_path: Path) -> Path:
    block = re.findall(r"```toml\n(.*?)```", README.read_text(), flags=re.S)[0]
    path = tmp_path / "four.toml"
    path.write_text(block)
    return path


def test_a_file_is_described(tmp_path, capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["games", str(_four(tmp_path))]) == 0
    out = capsys.readouterr().out
    assert "Four straight, a valid game file" in out
    assert "5 rows x 5 columns" in out
    # Four in a row on 5x5, rows and columns only: 2 places in each of 5 rows and 5 columns.
    assert f"{2 * 5 + 2 * 5} winning patterns for each player" in out
    assert main(["games", str(_four(tmp_path)), "--json"]) == 0
    row = json.loads(capsys.readouterr().out)
    assert row["win_patterns"] == 20 and row["pieces"] == 26


def test_the_shipped_games_count_their_lines(capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["games", "--json"]) == 0
    counts = {r["name"]: r["win_patterns"] for r in json.loads(capsys.readouterr().out)}
    # Connect Four: 24 horizontal, 21 vertical, 12 + 12 diagonal; tic-tac-toe: 3 + 3 + 2.
    assert counts["connect4"] == 24 + 21 + 12 + 12
    assert counts["tictactoe"] == 8

"""Every mistake a user types is one line on stderr naming what is wrong, exit status 2,
nothing on stdout and nothing written: each row run through the real command, in its own
process, as a person would meet it."""

from __future__ import annotations

import re
import socket
import subprocess
import sys
from pathlib import Path

import pytest

SHOWME = [sys.executable, "-m", "showme.clients.cli"]
DIALOGD = [sys.executable, "-m", "showme.service.daemon.dialogd"]
README = Path(__file__).resolve().parents[2] / "README.md"


def refused(argv: list[str], cwd: Path, said: str) -> str:
    """Run a command that must be refused, and return its one line."""
    done = subprocess.run(argv, cwd=cwd, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2, (done.returncode, done.stderr)
    assert done.stdout == ""
    line = done.stderr.strip()
    assert line and "\n" not in line and "Traceback" not in line, done.stderr
    assert re.search(said, line), line
    return line


@pytest.mark.parametrize("episodes", ["0", "-3"])
def test_eval_with_no_episodes(tmp_path: Path, episodes: str) -> None:
    refused([*SHOWME, "eval", "--episodes", episodes], tmp_path, r"--episodes: .* give 1 or more")


@pytest.mark.parametrize(
    ("option", "value", "said"),
    [
        ("--noise", "1.5", r"--noise: 1.5 is not a probability"),
        ("--pu", "0", r"--pu: 0 is out of range"),
        ("--max-turns", "-1", r"--max-turns: -1 is below 1"),
    ],
)
def test_teach_with_a_value_out_of_range(
    tmp_path: Path, option: str, value: str, said: str
) -> None:
    # Over the daemons (the default) and in this process alike: refused before either starts.
    db = tmp_path / "t.db"
    refused([*SHOWME, "teach", option, value, "--db", str(db)], tmp_path, said)
    refused([*SHOWME, "teach", "--in-process", option, value, "--db", str(db)], tmp_path, said)
    assert not db.exists()


@pytest.mark.parametrize("command", ["replay", "import"])
def test_a_log_that_is_not_there(tmp_path: Path, command: str) -> None:
    db = tmp_path / "x.db"
    extra = ["--db", str(db)] if command == "import" else []
    refused([*SHOWME, command, "nosuch.jsonl", *extra], tmp_path, r"nosuch.jsonl: no such file")
    assert not db.exists()


def test_dialogd_on_a_port_in_use(tmp_path: Path) -> None:
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        refused(
            [*DIALOGD, "--listen", f"tcp/127.0.0.1:{port}", "--db", str(tmp_path / "d.db")],
            tmp_path,
            rf"dialogd: --listen tcp/127.0.0.1:{port}: address already in use",
        )
    assert not (tmp_path / "d.db").exists()


def _game_file(folder: Path, each: int) -> Path:
    block = re.findall(r"```toml\n(.*?)```", README.read_text(), flags=re.S)[0]
    path = folder / "four.toml"
    path.write_text(block.replace("each = 13", f"each = {each}"))
    return path


def test_a_game_whose_supply_cannot_make_a_win(tmp_path: Path) -> None:
    game = _game_file(tmp_path, each=1)
    said = r"four.toml, line \d+, field rules.wins.0: no player can make this win"
    # Refused before dialogd or any session starts, on every command that takes a game.
    refused([*SHOWME, "teach", "--game", str(game), "--db", str(tmp_path / "t.db")], tmp_path, said)
    refused([*SHOWME, "eval", "--game", str(game), "--episodes", "1"], tmp_path, said)
    refused([*SHOWME, "games", str(game)], tmp_path, said)
    assert not (tmp_path / "t.db").exists()


def test_a_game_file_that_is_not_there(tmp_path: Path) -> None:
    line = refused([*SHOWME, "teach", "--game", "nosuch.toml"], tmp_path, r"nosuch.toml: no such")
    assert "unknown game" not in line


def test_export_of_nobody_leaves_no_file(tmp_path: Path) -> None:
    db = tmp_path / "ada.db"
    subprocess.run(
        [*SHOWME, "teach", "--in-process", "--learner", "ada", "--db", str(db), "--max-turns", "2"],
        check=True,
        capture_output=True,
    )
    out = tmp_path / "nobody.jsonl"
    argv = [*SHOWME, "export", "--learner", "nobody", "--db", str(db), "-o", str(out)]
    refused(argv, tmp_path, r"no learner 'nobody' in .*nothing was written")
    assert not out.exists()


def test_sessions_on_a_folder_that_does_not_exist(tmp_path: Path) -> None:
    missing = tmp_path / "nonexistent" / "dir"
    refused([*SHOWME, "sessions", "--db", str(missing / "x.db")], tmp_path, r"no such folder")
    assert not missing.parent.exists()

"""A `--config` Zenoh refuses is one line naming the file and the problem, exit 2, for
every daemon and client (dialogd, robotd, the simulated and the terminal teacher): a file
that is not there, one that is not JSON5, one with a field Zenoh does not know."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from showme.stack import showme_cmd

COMMANDS = {
    "dialogd": [sys.executable, "-m", "showme.service.daemon.dialogd", "--db", "memory:"],
    "robotd": [sys.executable, "-m", "showme.robotd.cli", "--symbolic"],
    "simteacher": showme_cmd("simteacher", "--game", "tictactoe", "--wait", "1"),
    "teacher": showme_cmd("teacher", "--game", "tictactoe", "--wait", "1"),
}


def _configs(folder: Path) -> dict[str, tuple[Path, str]]:
    broken = folder / "broken.json5"
    broken.write_text("{ mode: [")
    unknown = folder / "unknown.json5"
    unknown.write_text('{ mode: "peer", nonsense: 3 }')
    return {
        "missing": (folder / "missing.json5", "No such file"),
        "broken": (broken, "expected"),
        "unknown": (unknown, "unknown field `nonsense`"),
    }


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_a_bad_config_is_one_line(command: str, tmp_path: Path) -> None:
    for name, (path, reason) in _configs(tmp_path).items():
        done = subprocess.run(
            [*COMMANDS[command], "--config", str(path)],
            capture_output=True,
            text=True,
            timeout=60,
            stdin=subprocess.DEVNULL,
        )
        lines = done.stderr.strip().splitlines()
        assert done.returncode == 2, (command, name, done.stderr)
        assert len(lines) == 1, (command, name, done.stderr)
        assert str(path) in lines[0] and reason in lines[0], (command, name, lines)
        assert "Traceback" not in done.stderr

"""A person who pauses a session is told the whole command that takes it up again, and
that command does: the session paused under `showme teach` (whose dialogd went with it) is
resumed by the printed `showme teach ... --session ID` on the same database."""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

SHOWME = [sys.executable, "-m", "showme.clients.cli"]


def _pause(argv: list[str], cwd: Path) -> str:
    done = subprocess.run(
        argv, cwd=cwd, input="\nquit\n", capture_output=True, text=True, timeout=180
    )
    assert done.returncode == 0, done.stderr
    said = re.search(r"paused: resume it with (showme .*)$", done.stderr, flags=re.M)
    assert said, done.stderr
    return said.group(1)


def test_the_printed_command_resumes_the_session(tmp_path: Path) -> None:
    db = tmp_path / "mine.db"
    argv = ["teach", "--game", "tictactoe", "--teacher", "terminal", "--db", str(db)]
    hint = _pause([*SHOWME, *argv], tmp_path)
    words = shlex.split(hint)
    assert words[:2] == ["showme", "teach"] and "--db" in words and "--session" in words
    session = words[words.index("--session") + 1]
    again = _pause([*SHOWME, *words[1:]], tmp_path)
    assert again == hint  # the same session, paused again: nothing new was started
    listed = subprocess.run(
        [*SHOWME, "sessions", "--db", str(db), "--json"], capture_output=True, text=True
    )
    assert listed.stdout.count('"session_id"') == 1 and session in listed.stdout

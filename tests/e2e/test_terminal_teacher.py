"""A person at the terminal, played through a pseudo-terminal: a whole session with a
pause in the middle and a resume from a second `showme teacher`."""

from __future__ import annotations

import re
import signal
import sys
from pathlib import Path

import pexpect
from conftest import Processes, export_and_replay

from showme.bus import Bus, wait_alive

PROMPTS = [r"press a key", r"yes/no > ", r"demo > ", pexpect.EOF]
TIMEOUT_S = 30


def _teacher(procs: Processes, *args: str) -> pexpect.spawn:
    argv = ["-m", "showme.clients.cli", "teacher", "--connect", procs.endpoint, *args]
    child = pexpect.spawn(
        sys.executable,
        argv,
        encoding="utf-8",
        timeout=TIMEOUT_S,
        dimensions=(50, 160),
        env={"NO_COLOR": "1", "TERM": "dumb"},
    )
    return child


def _answer_until(child: pexpect.spawn, quit_at_question: bool) -> str:
    """Answer every prompt: a bottom-row win when asked for one (`none` after), `yes`
    otherwise, asking for `help` once; or quit at the first yes/no question."""
    demos, helped = 0, False
    while True:
        index = child.expect(PROMPTS)
        if index == 0:
            child.sendline("go")
        elif index == 1 and quit_at_question:
            child.sendline("quit")
            child.expect(pexpect.EOF)
            return "paused"
        elif index == 1:
            if not helped:
                child.sendline("help")
                child.expect("pause the session")
                helped = True
            child.sendline("yes")
        elif index == 2 and demos:
            child.sendline("none")
        elif index == 2:
            for cell in (6, 7, 8):
                child.sendline(f"X {cell}")
                child.expect("demo > ")
            child.sendline("done 6 7 8")
            demos += 1
        else:
            return "ended"


def test_terminal_teacher_through_a_session_with_a_pause(
    procs: Processes, client: Bus, tmp_path: Path
) -> None:
    db = f"sqlite:///{tmp_path / 'events.db'}"
    procs.dialogd("--no-robot", "--db", db)
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    first = _teacher(procs, "--learner", "person", "--game", "tictactoe", "--max-turns", "4")
    assert _answer_until(first, quit_at_question=True) == "paused"
    before = first.before or ""
    session = re.search(r"--session (s-[0-9a-f]+)", before)
    assert session, before
    second = _teacher(procs, "--session", session.group(1))
    second.expect("RequestInfo")  # the question it paused on is asked again
    assert _answer_until(second, quit_at_question=False) == "ended"
    transcript = second.before or ""
    assert "full knowledge" in transcript
    second.close()
    assert second.exitstatus == 0
    export_and_replay(db, "person", tmp_path)  # paused with quit, resumed later: it replays


def test_terminal_teacher_is_told_when_dialogd_goes_and_comes_back(
    procs: Processes, client: Bus, tmp_path: Path
) -> None:
    db = f"sqlite:///{tmp_path / 'events.db'}"
    dialogd = procs.dialogd("--no-robot", "--db", db)
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    child = _teacher(procs, "--learner", "p2", "--game", "tictactoe", "--max-turns", "3")
    child.expect("press a key")
    procs.stop(dialogd, signal.SIGKILL)
    child.expect("dialogd went away")  # told while the question is still on the screen
    procs.dialogd("--no-robot", "--db", db)
    child.expect("dialogd is here")
    child.sendline("go")  # the answer to the question still on the screen counts
    assert _answer_until(child, quit_at_question=False) == "ended"
    assert "full knowledge" in (child.before or "")

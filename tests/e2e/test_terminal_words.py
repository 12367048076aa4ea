"""What the terminal says when something is not as a person expects: dialogd away, and
the command that takes a paused session up again, which must work as printed."""

from __future__ import annotations

import re
import shlex
import subprocess
from pathlib import Path

import pexpect

from showme.stack import free_port, showme_cmd

ENV = {"NO_COLOR": "1", "TERM": "dumb"}


def test_with_dialogd_away_the_teacher_is_told_what_to_start() -> None:
    endpoint = f"tcp/127.0.0.1:{free_port()}"
    ran = subprocess.run(
        showme_cmd("teacher", "--connect", endpoint, "--wait", "1", "--game", "tictactoe"),
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert ran.returncode != 0
    assert f"dialogd at {endpoint} is not running" in ran.stderr
    assert f"start it with `dialogd --listen {endpoint}`" in ran.stderr
    assert "nobody answered" not in ran.stderr and len(ran.stderr.splitlines()) == 1


def _spawn(argv: list[str]) -> pexpect.spawn:
    return pexpect.spawn(
        argv[0], argv[1:], encoding="utf-8", timeout=60, dimensions=(50, 400), env=ENV
    )


def test_help_names_the_command_that_resumes_and_it_does(tmp_path: Path) -> None:
    db = f"sqlite:///{tmp_path / 'events.db'}"
    argv = showme_cmd("teach", "--teacher", "terminal", "--game", "tictactoe")
    first = _spawn([*argv, "--db", db, "--symbolic"])
    first.expect("begin")
    first.sendline("go")
    first.expect("demo > ")
    first.sendline("help")
    first.expect("demo > ")
    helped = " ".join((first.before or "").split())
    first.sendline("quit")
    first.expect(pexpect.EOF)
    paused = re.search(r"resume it with +(showme [^\r\n]+)", first.before or "")
    assert paused, first.before
    command = paused.group(1).strip()
    assert command in helped  # the help names the same command
    words = shlex.split(command)
    second = _spawn([*showme_cmd(*words[1:])])
    second.expect("Could you show me a way to win")  # the question it paused on
    second.expect("demo > ")
    second.sendline("quit")
    second.expect(pexpect.EOF)

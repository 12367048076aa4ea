"""Demonstrations at the real terminal as a person makes them: a mark that leaves a
piece out or has a gap is shown back and asked about, and either player's win is taken."""

from __future__ import annotations

from pathlib import Path

import pexpect

from showme.stack import showme_cmd

DEMO, CONFIRM = "demo > ", r"Is that the win you mean\? \(yes / no\) > "


def _teach(game: str, tmp_path: Path) -> pexpect.spawn:
    """A person's terminal session of `game`, on the symbolic robot and its own store."""
    argv = showme_cmd("teach", "--teacher", "terminal", "--game", game, "--symbolic")
    db = f"sqlite:///{tmp_path / 'events.db'}"
    return pexpect.spawn(
        argv[0], [*argv[1:], "--db", db], encoding="utf-8", timeout=60,
        dimensions=(50, 200), env={"NO_COLOR": "1", "TERM": "dumb"},
    )  # fmt: skip


def test_a_mark_a_person_may_not_mean_is_asked_about_and_red_may_win(tmp_path: Path) -> None:
    child = _teach("connect4", tmp_path)
    child.expect("begin")
    child.sendline("go")
    child.expect("Set up a win for yellow")
    child.expect(DEMO)
    for column in range(4):
        child.sendline(f"Y {column}")
        child.expect(DEMO)
    child.sendline("done 0 1 2")  # four placed, three marked
    child.expect(CONFIRM)
    assert "You marked cells 0 1 2" in (child.before or "")
    assert "4 pieces on the board and you marked 3" in " ".join((child.before or "").split())
    child.sendline("no")
    child.expect(DEMO)
    child.sendline("done 0 1 2 3 4")  # an empty cell
    child.expect("those cells are empty")
    child.expect(DEMO)
    for _ in range(4):
        child.sendline("undo")
        child.expect(DEMO)
    for move in ("Y 4", "R 0", "Y 5", "R 1", "Y 6", "R 2", "Y 4", "R 3"):
        child.sendline(move)
        child.expect(DEMO)
    child.sendline("done 0 1 2 3")  # red's four: taken, nothing to ask about
    index = child.expect([r"yes/no > ", CONFIRM, "not all", DEMO])
    assert index == 0, child.before
    child.sendline("quit")
    child.expect(pexpect.EOF)


def test_a_gap_in_the_mark_is_asked_about(tmp_path: Path) -> None:
    child = _teach("tictactoe", tmp_path)
    child.expect("begin")
    child.sendline("go")
    child.expect(DEMO)
    for move in ("X 0", "O 3", "X 2", "O 4", "X 8"):
        child.sendline(move)
        child.expect(DEMO)
    child.sendline("done 0 2 8")
    child.expect(CONFIRM)
    assert "do not touch one another" in " ".join((child.before or "").split())
    child.sendline("yes")  # meant as marked: the robot takes it as shown
    index = child.expect([r"yes/no > ", DEMO])
    assert index == 0, child.before
    child.sendline("quit")
    child.expect(pexpect.EOF)

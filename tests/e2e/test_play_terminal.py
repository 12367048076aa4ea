"""A person plays the robot in the terminal (pexpect, a real SQLite file): a bad move is
named and asked again, `quit` leaves the game in the learner's stream, and the same
command takes it up with the moves already made on the board."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pexpect

from showme.schema.events import GameEnded, MovePlayed
from showme.service.store import open_store

TIMEOUT_S = 60
PROMPT = r"your move \(a cell 0-8, add ' won' if it wins, or quit\)> "
VERDICT = r"yes/no \(or quit\)> "


def _play(db: Path) -> pexpect.spawn:
    argv = ["-m", "showme.clients.cli", "play", "--game", "tictactoe", "--learner", "tim",
            "--db", str(db), "--opponent", "terminal", "--games", "1", "--depth", "3"]  # fmt: skip
    return pexpect.spawn(
        sys.executable,
        argv,
        encoding="utf-8",
        timeout=TIMEOUT_S,
        dimensions=(50, 160),
        env={"NO_COLOR": "1", "TERM": "dumb"},
    )


def _moves(db: Path) -> list[MovePlayed]:
    store = open_store(f"sqlite:///{db}")
    try:
        return [r.event for r in store.read("tim") if isinstance(r.event, MovePlayed)]
    finally:
        store.close()


def test_a_person_plays_quits_and_comes_back(tmp_path: Path) -> None:
    db = tmp_path / "learners.db"
    teach = [sys.executable, "-m", "showme.clients.cli", "teach", "--in-process", "--game",
             "tictactoe", "--learner", "tim", "--db", str(db), "--json"]  # fmt: skip
    subprocess.run(teach, check=True, capture_output=True, timeout=120)
    child = _play(db)
    child.expect(PROMPT)  # the robot opened; the person plays second
    child.sendline("nine")
    child.expect("not a move: 'nine'")
    taken = _moves(db)[0].cell
    child.sendline(str(taken))
    child.expect(f"{taken} is not a legal move now")
    mine = next(c for c in range(9) if c != taken)
    child.sendline(str(mine))
    child.expect(PROMPT)
    child.sendline("quit")
    child.expect("the game waits where you left it")
    child.expect(pexpect.EOF)
    left = _moves(db)
    assert [m.by for m in left] == ["robot", "opponent", "robot"] and left[1].cell == mine
    child = _play(db)
    candidates = iter(range(9))
    while True:
        index = child.expect(
            [PROMPT, VERDICT, r"game 1 \(the robot first\): (the robot won|a draw)"]
        )
        if index == 2:
            break
        child.sendline(str(next(candidates)) if index == 0 else "yes")
    child.expect(pexpect.EOF)
    moves = _moves(db)
    assert [m.cell for m in moves[:3]] == [m.cell for m in left]
    assert [m.ply for m in moves] == list(range(len(moves)))
    store = open_store(f"sqlite:///{db}")
    try:
        ended = [r.event for r in store.read("tim") if isinstance(r.event, GameEnded)]
    finally:
        store.close()
    assert len(ended) == 1 and ended[0].result in ("robot", "draw")

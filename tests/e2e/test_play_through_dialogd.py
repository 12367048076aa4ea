"""A person plays the robot through dialogd over Zenoh (real dialogd, loopback, a real
SQLite file, the real `showme play --connect ... --opponent terminal` under pexpect).
dialogd hosts the game as events in the learner's stream; it is killed with SIGKILL in
the middle of the game and restarted, and the game goes on from its last committed move:
the move sent while it was gone is asked for again, nothing committed is lost or doubled.
The person's unseen win is confirmed and shown in a learning turn, over the wire too."""

from __future__ import annotations

import signal
import sys
from pathlib import Path

import pexpect
import pytest
from pydantic import BaseModel

from showme.bus import Bus, BusError, wait_alive
from showme.schema.events import DemonstrationObserved, GameEnded, MovePlayed, SessionStarted
from showme.schema.wire import (
    ErrorReply,
    GameView,
    GetGame,
    PlayMove,
    ReadStream,
    StartGame,
    StreamEvents,
)
from tests.e2e.conftest import Processes, export_and_replay, paper_learner_after_a_game, until

MOVE = r"your move \(a column 0-6, add ' won' if it wins, or quit\)> "
VERDICT = r"Robot: (.*)\r?\n.*yes/no \(or quit\)> "
LINE = (0, 7, 14, 21)


def _stream(client: Bus) -> tuple:  # type: ignore[type-arg]
    return client.expect(
        client.keys.dialogd("stream"), ReadStream(learner="ada"), StreamEvents
    ).events


def test_a_game_through_dialogd_survives_its_death(
    procs: Processes, client: Bus, tmp_path: Path
) -> None:
    db_file = tmp_path / "events.db"
    paper_learner_after_a_game(db_file)
    db = f"sqlite:///{db_file}"
    dialogd = procs.dialogd("--no-robot", "--db", db)
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    argv = ["-m", "showme.clients.cli", "play", "--connect", procs.endpoint, "--learner", "ada",
            "--opponent", "terminal", "--games", "1", "--depth", "2", "--learn"]  # fmt: skip
    child = pexpect.spawn(sys.executable, argv, encoding="utf-8", timeout=60,
                          dimensions=(60, 160), env={"NO_COLOR": "1", "TERM": "dumb"})  # fmt: skip
    for _ in range(2):
        child.expect(MOVE)
        child.sendline("0")
    child.expect(MOVE)
    committed = _stream(client)
    assert [e.by for e in committed if isinstance(e, MovePlayed)][-4:] == ["opponent", "robot"] * 2
    procs.stop(dialogd, signal.SIGKILL)
    child.sendline("0")  # sent to a dialogd that is gone
    child.expect("dialogd went away")
    procs.dialogd("--no-robot", "--db", db)
    child.expect("dialogd is back")
    child.expect(MOVE)  # the move that was lost is asked again
    assert _stream(client) == committed  # nothing committed was lost, nothing added
    child.sendline("0")
    child.expect(MOVE)
    child.sendline("0 won")
    child.expect(r"which cells make your line\? .*> ")
    child.sendline(" ".join(map(str, LINE)))
    child.expect(VERDICT)
    assert "does not see a win" in child.match.group(1)
    child.sendline("yes")
    child.expect(r"\(press a key and Enter to begin\) > ")  # the learning turn, over Zenoh
    child.sendline("go")
    child.expect("demo > ")
    for _ in LINE:
        child.sendline("Y 0")
        child.expect("demo > ")
    child.sendline("done " + " ".join(map(str, LINE)))
    child.expect(r"game 1 \(the opponent first\): the opponent won")
    child.expect(pexpect.EOF)
    events = until(lambda: _stream(client), what="the stream")
    assert events[: len(committed)] == committed
    game = [e for e in events if isinstance(e, MovePlayed) and e.session_id == "ada.game-2"]
    assert [m.ply for m in game] == list(range(len(game)))
    assert [m.cell for m in game if m.by == "opponent"] == list(LINE)
    ended = [e for e in events if isinstance(e, GameEnded)][-1]
    assert ended.lesson is not None and ended.lesson.kind == "unseen_loss"
    lesson = [e for e in events if isinstance(e, SessionStarted)][-1]
    assert lesson.policy == "play" and lesson.teacher == "terminal"
    shown = [e for e in events if isinstance(e, DemonstrationObserved)][-1]
    assert shown.session_id == lesson.session_id and shown.demonstration.pattern == LINE
    export_and_replay(db, "ada", tmp_path)  # the robot's moves are its search's, after the kill


def test_the_wire_refuses_bad_game_commands_in_one_line(procs: Processes, client: Bus,
                                                        tmp_path: Path) -> None:  # fmt: skip
    """Each refusal has its code and changes nothing in the stream."""
    db_file = tmp_path / "events.db"
    paper_learner_after_a_game(db_file)
    procs.dialogd("--no-robot", "--db", f"sqlite:///{db_file}")
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    before = _stream(client)

    def refused(message: BaseModel, key: str) -> ErrorReply:
        with pytest.raises(BusError) as caught:
            client.request(client.keys.dialogd(key), message)
        assert isinstance(caught.value.reply, ErrorReply), caught.value
        return caught.value.reply

    assert refused(GetGame(learner="ada"), "game").code == "no_game"
    assert refused(GetGame(learner="nobody"), "game").code == "no_game"
    assert refused(GetGame(learner="../x"), "game").code == "bad_name"
    assert refused(PlayMove(learner="ada", ply=0, cell=3), "game-move").code == "no_game"
    assert refused(GetGame(learner="ada"), "game-move").code == "malformed"  # wrong key
    assert _stream(client) == before
    view = client.expect(client.keys.dialogd("game-start"), StartGame(learner="ada"), GameView)
    assert view.waiting == "move" and view.ply == 0  # the person moves first
    assert refused(PlayMove(learner="ada", ply=0, cell=40), "game-move").code == "illegal_move"
    assert refused(PlayMove(learner="ada", ply=5, cell=3), "game-move").code == "out_of_turn"
    won = PlayMove(learner="ada", ply=0, cell=3, won=True, cells=(3, 10))
    assert refused(won, "game-move").code == "bad_answer"  # cell 10 holds nothing of theirs
    started = _stream(client)
    assert len(started) == len(before) + 1 and started[-1].type == "GameStarted"

"""Over the wire a game is a name, never a path: a StartSession naming a file is refused
in one line as `unknown_game` and dialogd reads nothing; a file in a folder dialogd was
started with (`--games-dir`) is taken by its name; the local command keeps `--game PATH`
(it registers the file's folder with the dialogd it starts itself)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pexpect
from conftest import Processes

from showme.bus import Bus, wait_alive
from showme.schema.events import GameStarted, MovePlayed
from showme.schema.wire import ErrorReply, ReadStream, SessionInfo, StreamEvents, decode
from showme.service.store import open_store
from showme.stack import showme_cmd

GAME = """
name = "three-straight"
title = "Three straight"
piece_word = "stone"
owner_feature = "color"

[board]
rows = 4
cols = 4

[[features]]
name = "color"
values = ["W", "B"]
words = ["white", "black"]

[[players]]
name = "white"
owns = "W"

[[players]]
name = "black"
owns = "B"

[supply]
each = 8

[rules]
[[rules.wins]]
shape = "line"
length = 3
directions = ["horizontal", "vertical"]
"""


def _start(bus: Bus, game: str, learner: str) -> Any:
    payload = {"type": "StartSession", "learner": learner, "game": game}
    replies = list(
        bus.session.get(bus.keys.dialogd("start"), payload=json.dumps(payload), timeout=20)
    )
    assert replies, "dialogd did not answer"
    return decode(bytes(replies[0].ok.payload.to_bytes()))


def test_a_path_is_refused_and_a_registered_name_is_taken(
    procs: Processes, client: Bus, tmp_path: Path
) -> None:
    games = tmp_path / "games"
    games.mkdir()
    (games / "three.toml").write_text(GAME)
    outside = tmp_path / "outside.toml"
    outside.write_text(GAME)
    db = f"sqlite:///{tmp_path / 'events.db'}"
    procs.dialogd("--no-robot", "--db", db, "--games-dir", str(games))
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    for game in (str(outside), str(games / "three.toml"), "../outside", "/etc/passwd"):
        reply = _start(client, game, "p1")
        assert isinstance(reply, ErrorReply), (game, reply)
        assert reply.code == "unknown_game" and "\n" not in reply.message
        assert "by name" in reply.message
    store = open_store(db)
    assert store.read_all() == []
    store.close()
    info = _start(client, "three", "p2")
    assert isinstance(info, SessionInfo) and info.status == "running"
    assert info.game == str((games / "three.toml").resolve())  # events name the file
    shipped = _start(client, "tictactoe", "p3")
    assert isinstance(shipped, SessionInfo)


def test_without_games_dir_only_shipped_games(
    procs: Processes, client: Bus, tmp_path: Path
) -> None:
    path = tmp_path / "three.toml"
    path.write_text(GAME)
    procs.dialogd("--no-robot")
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    reply = _start(client, str(path), "p1")
    assert isinstance(reply, ErrorReply) and reply.code == "unknown_game"
    assert "--games-dir" in reply.message


def test_the_local_command_keeps_game_path(tmp_path: Path) -> None:
    path = tmp_path / "three.toml"
    path.write_text(GAME)
    db = tmp_path / "local.db"
    done = subprocess.run(
        showme_cmd(
            "teach",
            "--game",
            str(path),
            "--teacher",
            "sim",
            "--policy",
            "best",
            "--seed",
            "1",
            "--db",
            str(db),
            "--symbolic",
            "--json",
        ),
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    printed = json.loads(done.stdout)
    assert printed["knowledge"]["full_knowledge"], printed["knowledge"]


def test_a_missing_games_dir_is_one_line(tmp_path: Path) -> None:
    done = subprocess.run(
        [*showme_cmd()[:2], "showme.service.daemon.dialogd", "--games-dir", str(tmp_path / "no")],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 2
    assert done.stderr.strip().count("\n") == 0 and "no such folder" in done.stderr


def test_a_teacher_names_its_own_file_to_a_dialogd_that_has_it(
    procs: Processes, tmp_path: Path
) -> None:
    games = tmp_path / "games"
    games.mkdir()
    (games / "three.toml").write_text(GAME)
    procs.dialogd("--no-robot", "--games-dir", str(games))
    done = subprocess.run(
        showme_cmd(
            "simteacher",
            "--connect",
            procs.endpoint,
            "--game",
            str(games / "three.toml"),
            "--learner",
            "s1",
            "--seed",
            "1",
            "--json",
        ),
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["knowledge"]["full_knowledge"]


def test_play_names_its_own_file_to_a_dialogd_that_has_it(
    procs: Processes, client: Bus, tmp_path: Path
) -> None:
    """`showme play --connect --game PATH` sends the game as `teach` does, by the file's
    name: dialogd hosts the game of the learner it taught from that file."""
    games = tmp_path / "games"
    games.mkdir()
    path = games / "three.toml"
    path.write_text(GAME)
    procs.dialogd("--no-robot", "--db", str(tmp_path / "events.db"), "--games-dir", str(games))
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    teach = ["simteacher", "--connect", procs.endpoint, "--game", str(path), "--learner", "s1"]
    taught = subprocess.run(
        showme_cmd(*teach, "--seed", "1", "--json"),
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert taught.returncode == 0, taught.stderr
    argv = ["-m", "showme.clients.cli", "play", "--connect", procs.endpoint, "--game",
            str(path), "--learner", "s1", "--opponent", "terminal", "--games", "1",
            "--depth", "2"]  # fmt: skip
    child = pexpect.spawn(sys.executable, argv, encoding="utf-8", timeout=60,
                          dimensions=(60, 160), env={"NO_COLOR": "1", "TERM": "dumb"})  # fmt: skip
    move = r"your move \(a cell 0-15, add ' won' if it wins, or quit\)> "
    child.expect(move)  # the robot moved first (the learner's first game)
    stream = client.expect(client.keys.dialogd("stream"), ReadStream(learner="s1"), StreamEvents)
    robot = [e.cell for e in stream.events if isinstance(e, MovePlayed)]
    cell = next(c for c in range(16) if c not in robot)  # a free cell (no gravity here)
    child.sendline(str(cell))
    child.expect(move)
    child.sendline("quit")
    child.expect("the game waits where you left it")
    child.expect(pexpect.EOF)
    events = client.expect(
        client.keys.dialogd("stream"), ReadStream(learner="s1"), StreamEvents
    ).events
    started = [e for e in events if isinstance(e, GameStarted)]
    assert len(started) == 1
    mine = [e for e in events if isinstance(e, MovePlayed) and e.by == "opponent"]
    assert [e.cell for e in mine] == [cell]

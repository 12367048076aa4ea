"""The web server's socket against every bad message a page (or anything else) could send:
real dialogd and `showme web` on loopback, a plain WebSocket client. Every bad message is
answered with a refusal in words, and the socket stays up: a good command after them all
is still served."""

from __future__ import annotations

import json
import random
from collections.abc import Iterator
from typing import Any

from conftest import Processes
from test_web_teacher import start_web
from websockets.sync.client import ClientConnection, connect

SERVED = {"started", "watching", "paused", "game", "accepted"}
PUSHED = {"hello", "presence", "session", "knowledge", "question", "status", "sessions"}
BAD_VALUES: tuple[Any, ...] = (
    None, "banana", "", -1, 10**40, 3.5, True, [], ["banana"], [None], {}, {"a": 1}, "x" * 5000,
)  # fmt: skip
FIELDS = ("learner", "game", "policy", "seed", "session", "ply", "cell", "cells", "won",
          "depth", "verdict", "correlation_id", "answer")  # fmt: skip
OPS = ("start", "watch", "resume", "pause", "play", "game", "game-move", "game-judge", "answer")


def bad_commands(seed: int = 0, count: int = 160) -> Iterator[dict[str, Any]]:
    """Each op with each field set to each bad value, then random mixtures of them."""
    for op in OPS:
        for name in FIELDS:
            for value in BAD_VALUES[:4]:
                yield {"op": op, name: value, **({"learner": "zz"} if name != "learner" else {})}
    rng = random.Random(seed)
    for _ in range(count):
        command: dict[str, Any] = {"op": rng.choice([*OPS, None, 7, "drop-tables"])}
        for name in rng.sample(FIELDS, rng.randint(0, 5)):
            command[name] = rng.choice(BAD_VALUES)
        yield command


def reply(socket: ClientConnection) -> dict[str, Any]:
    """The answer to the last command (messages the server pushes are passed over)."""
    while True:
        message = json.loads(socket.recv(timeout=30))
        if message["kind"] not in PUSHED:
            return dict(message)


def test_every_bad_message_is_refused_and_the_socket_stays_up(procs: Processes) -> None:
    procs.dialogd("--no-robot")
    url = start_web(procs).replace("http://", "ws://") + "ws"
    with connect(url) as socket:
        for raw in ("not json", "[1, 2]", "42", "null", b"\x00\xff"):
            socket.send(raw)
            answer = reply(socket)
            assert answer["kind"] == "refused" and answer["message"], (raw, answer)
        refused = 0
        for command in bad_commands():
            socket.send(json.dumps(command))
            answer = reply(socket)
            if answer["kind"] in SERVED:
                continue  # a mixture that happens to be a good command is served
            assert answer["kind"] == "refused", (command, answer)
            assert isinstance(answer["message"], str) and answer["message"], (command, answer)
            assert "Traceback" not in answer["message"]
            refused += 1
        assert refused > 500
        socket.send(json.dumps({"op": "list"}))
        while (answer := json.loads(socket.recv(timeout=30)))["kind"] != "sessions":
            pass
        assert isinstance(answer["sessions"], list)

"""A teacher for showme written from the wire documentation alone (README, "The wire for
a third-party client"): only `zenoh` (pip install eclipse-zenoh) and `json`, no showme.

It starts a tic-tac-toe session on a running dialogd and answers until the session ends:
Start with Start, Finish with Finish, the first request for a way to win with three X
along the bottom row, the next ones with Negate (there are no more), and every yes/no
question with Affirm. Prints the session id and how it ended as one JSON line.

    python examples/minimal_teacher.py --connect tcp/127.0.0.1:7447 --learner ada
    python examples/minimal_teacher.py --config teacher-ada-client.json5 --identity teacher-ada
"""

from __future__ import annotations

import argparse
import json
import queue
import sys
import time
from typing import Any

import zenoh

PREFIX = "showme"
BOTTOM_ROW_OF_X = {
    "rows": 3,
    "cols": 3,
    # cells is flat, cell = row * cols + col, row 0 at the bottom; each cell a stack
    "cells": [["X"], ["X"], ["X"], [], [], [], [], [], []],
}


class Refused(RuntimeError):
    """dialogd answered with an ErrorReply, or nobody answered."""


def request(session: Any, identity: str, command: str, message: dict[str, Any]) -> Any:
    """One query to dialogd on this identity's key; the reply's JSON (an ErrorReply raises)."""
    key = f"{PREFIX}/dialogd/{identity}/{command}"
    for reply in session.get(key, payload=json.dumps(message).encode(), timeout=30.0):
        if reply.ok is None:
            raise Refused(f"{key}: {reply.err.payload.to_bytes()!r}")
        answer = json.loads(reply.ok.payload.to_bytes())
        if answer["type"] == "ErrorReply":
            raise Refused(f"{key}: {answer['code']}: {answer['message']}")
        return answer
    raise Refused(f"{key}: nobody answered (is dialogd running, is --identity yours?)")


def answer_for(question: dict[str, Any], shown: list[bool]) -> dict[str, Any]:
    """The teacher act answering one robot act (`question["act"]["type"]`)."""
    kind = question["act"]["type"]
    if kind == "Start":
        return {"type": "TeacherStart"}
    if kind == "Finish":
        return {"type": "TeacherFinish"}
    if kind == "RequestNewWinCondition":
        if shown:
            return {"type": "Negate"}  # no other way to win to show
        shown.append(True)
        demonstration = {"board": BOTTOM_ROW_OF_X, "pattern": [0, 1, 2], "player": 1}
        return {"type": "Inform", "demonstration": demonstration}
    return {"type": "Affirm"}  # RequestInfo, RequestOtherPlayer: yes to everything


def wait_for_dialogd(session: Any, seconds: float = 30.0) -> None:
    """dialogd holds the liveliness token `showme/alive/dialogd` while it serves."""
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        if any(r.ok is not None for r in session.liveliness().get(f"{PREFIX}/alive/dialogd")):
            return
        time.sleep(0.2)
    raise Refused(f"no dialogd within {seconds:g} s")


def teach(session: Any, identity: str, learner: str) -> dict[str, Any]:
    wait_for_dialogd(session)
    start = {
        "type": "StartSession",
        "learner": learner,
        "game": "tictactoe",
        "policy": "best",
        "seed": 0,
        "params": {"max_turns": 40},
        "teacher": "minimal",
    }
    info = request(session, identity, "start", start)
    sid = info["session_id"]
    inbox: queue.Queue[dict[str, Any]] = queue.Queue()
    # Subscribe first, then ask for the pending question, so the first one is not missed.
    subscriber = session.declare_subscriber(
        f"{PREFIX}/session/{identity}/{sid}/*",
        lambda sample: inbox.put(json.loads(sample.payload.to_bytes())),
    )
    pending = request(session, identity, "pending", {"type": "GetPending", "session_id": sid})
    if pending.get("question"):
        inbox.put(pending["question"])
    answered: set[str] = set()
    shown: list[bool] = []
    status = pending["session"]["status"]
    while status == "running":
        message = inbox.get(timeout=60)
        if message["type"] == "SessionStatus":
            status = message["status"]
            continue
        if message["type"] != "AskQuestion" or message["correlation_id"] in answered:
            continue  # the same question may come both published and as the pending one
        answered.add(message["correlation_id"])
        act = answer_for(message["question"], shown)
        reply = request(
            session,
            identity,
            "answer",
            {
                "type": "AnswerQuestion",
                "correlation_id": message["correlation_id"],
                "session_id": sid,
                "answer": act,
            },
        )
        status = reply["status"]
    subscriber.undeclare()
    return {"session_id": sid, "status": status, "answered": len(answered)}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--connect", help="dialogd's (or the router's) endpoint")
    parser.add_argument("--config", help="a Zenoh JSON5 config file (TLS, certificates)")
    parser.add_argument("--identity", default="local", help="the chunk of every key you use")
    parser.add_argument("--learner", default="minimal", help="whose knowledge is taught")
    args = parser.parse_args()
    config = zenoh.Config.from_file(args.config) if args.config else zenoh.Config()
    if not args.config:
        config.insert_json5("mode", '"client"')
        config.insert_json5("scouting/multicast/enabled", "false")
    if args.connect:
        config.insert_json5("connect/endpoints", json.dumps([args.connect]))
    session = zenoh.open(config)
    try:
        print(json.dumps(teach(session, args.identity, args.learner)))
    except (Refused, queue.Empty) as error:
        print(f"minimal_teacher: {error or 'no question came within 60 s'}", file=sys.stderr)
        return 1
    finally:
        session.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())

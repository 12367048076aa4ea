"""A teacher plays a game against the robot that the session engine hosts: over Zenoh
(dialogd), or with the engine in this process. One loop for both; only `send` differs.

The loop shows the teacher each `GameView` and sends back what they say: a move
(`PlayMove`) when the game waits for one, a verdict (`JudgeClaim`) when the robot claims a
win or asks whether the teacher's is one. A refused move is named in one line and asked
again. Over Zenoh, a dialogd that goes away is waited for, and the game is taken up from
its last committed move (`GetGame`) when it is back.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Protocol

from pydantic import BaseModel

from showme.bus import Bus, BusError, wait_alive
from showme.clients.teachers.link import identity_hint, identity_refused
from showme.schema.wire import ErrorReply, GameView, GetGame, JudgeClaim, PlayMove, StartGame
from showme.service.daemon.dialogd import COMMAND_OF

COMMAND_TIMEOUT_S = 30.0
Send = Callable[[BaseModel], BaseModel]


class GameTeacher(Protocol):
    """Who plays the robot: a move or a verdict for each view (None: leave the game)."""

    def move(self, view: GameView) -> PlayMove | None: ...

    def verdict(self, view: GameView) -> bool | None: ...

    def cells(self, reason: str) -> tuple[int, ...] | None:
        """The cells of the teacher's winning line, asked for when they said they won
        without naming them and the robot sees no line there (`reason`)."""
        ...

    def notice(self, text: str) -> None: ...


class GameLeft(Exception):
    """The teacher left: the game waits in the learner's stream for them to come back."""


class DialogdGone(Exception):
    """No reply from dialogd: the game is taken up again when it is back."""


def play_one(send: Send, teacher: GameTeacher, start: StartGame) -> GameView:
    """Play the learner's game in play (or a new one) to its end. `GameLeft` when the
    teacher leaves; any other refusal ends in a `RuntimeError` with dialogd's line."""
    reply = send(start)
    sent: BaseModel = start
    while True:
        if isinstance(reply, ErrorReply):
            if reply.code == "bad_answer" and isinstance(sent, PlayMove) and not sent.cells:
                cells = teacher.cells(reply.message)  # a win the robot does not see
                if cells is None:
                    raise GameLeft()
                sent = sent.model_copy(update={"cells": cells})
                reply = send(sent)
                continue
            if reply.code not in ("illegal_move", "out_of_turn", "bad_answer"):
                raise RuntimeError(f"{reply.code}: {reply.message}")
            teacher.notice(reply.message)
            sent = GetGame(learner=start.learner)
            reply = send(sent)
            continue
        assert isinstance(reply, GameView)
        view = reply
        if view.waiting == "over":
            return view
        if view.waiting == "verdict":
            verdict = teacher.verdict(view)
            if verdict is None:
                raise GameLeft()
            sent = JudgeClaim(learner=view.learner, ply=view.ply, verdict=verdict)
            reply = send(sent)
            continue
        move = teacher.move(view)
        if move is None:
            raise GameLeft()
        sent = move
        reply = send(move)


def bus_sender(bus: Bus, notice: Callable[[str], None], wait_s: float = 600.0) -> Send:
    """`send` over Zenoh, to the key each message goes to. A request nobody answers
    waits for dialogd (up to `wait_s`) and then asks where the game stands, so a move or
    a verdict sent as dialogd died is asked for again rather than lost or sent twice. A
    request the router refuses for this identity while dialogd is up ends the game at
    once with the hint (a `RuntimeError`), instead of waiting for a dialogd that is there."""

    def request(message: BaseModel, again: bool = True) -> BaseModel:
        key = bus.keys.dialogd(COMMAND_OF[type(message).__name__])
        try:
            return bus.request(key, message, COMMAND_TIMEOUT_S)
        except BusError as error:
            if error.reply is not None:
                return error.reply
            if identity_refused(bus, error):
                if again:  # once more a moment later: a dialogd dying now is no refusal
                    time.sleep(1.0)
                    return request(message, again=False)
                raise RuntimeError(f"{error}{identity_hint(bus)}") from error
            raise DialogdGone(str(error)) from error

    def send(message: BaseModel) -> BaseModel:
        learner = str(getattr(message, "learner", ""))
        try:
            return request(message)
        except DialogdGone:
            pass
        while True:
            notice("dialogd went away: waiting for it to come back")
            deadline = time.monotonic() + wait_s
            while not wait_alive(bus, bus.keys.alive("dialogd"), 2.0):
                if time.monotonic() > deadline:
                    raise RuntimeError(f"no dialogd for {wait_s:g} s: the game waits in its stream")
            notice("dialogd is back: the game goes on from its last committed move")
            try:
                if isinstance(message, StartGame):
                    return request(message)
                return request(GetGame(learner=learner))
            except DialogdGone:
                continue

    return send

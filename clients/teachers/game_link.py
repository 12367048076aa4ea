"""A teacher plays a game against the robot that the session engine hosts: over Zenoh
(dialogd), or with the engine in this process. One loop for both; only `send` differs.

The loop shows the teacher each `GameView` and sends back what they say: a move
(`PlayMove`) when the game waits for one, a verdict (`JudgeClaim`) when the robot claims a
win or asks whether the teacher's is one. A refused move is named in one line and asked
again. Over Zenoh, a dialogd that goes away is waited for, and the game is taken up from
its last committed move (`GetGame`) when it is back.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

from pydantic import BaseModel

from showme.bus import Bus
from showme.clients.teachers.dialogd_calls import (
    GIVE_UP_S,
    DialogdCalls,
    DialogdGone,
    IdentityRefused,
)
from showme.schema.wire import ErrorReply, GameView, GetGame, JudgeClaim, PlayMove, StartGame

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


def bus_sender(bus: Bus, notice: Callable[[str], None], give_up_s: float = GIVE_UP_S) -> Send:
    """`send` over Zenoh, through `DialogdCalls`: a command nobody answers is not sent
    twice but followed by a `GetGame` (where the game stands), so a move or a verdict sent
    as dialogd died or stalled is asked for again rather than lost or played twice; a
    `StartGame` takes up the game in play, so it is sent again as it is. A dialogd gone for
    `give_up_s`, or a router that refuses this identity while dialogd is up, ends the game
    (a `RuntimeError` with the one line)."""
    calls = DialogdCalls(
        bus,
        notice,
        give_up_s=give_up_s,
        back="dialogd is back: the game goes on from its last committed move",
    )

    def send(message: BaseModel) -> BaseModel:
        learner = str(getattr(message, "learner", ""))
        again = None if isinstance(message, StartGame) else GetGame(learner=learner)
        try:
            return calls.request(message, again)
        except DialogdGone as error:
            raise RuntimeError(f"{error}: the game waits in its stream") from None
        except IdentityRefused as error:
            raise RuntimeError(str(error)) from None

    return send

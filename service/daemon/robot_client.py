"""dialogd's view of the robot: observe, render, reset, through robotd or in process.

`RemoteRobot` asks robotd over Zenoh; `LocalRobot` wraps a backend in this process (the
symbolic robot of `dialogd --no-robot`). Both raise `RobotUnavailable` when nobody answers,
which dialogd turns into a paused session rather than a lost turn.
"""

from __future__ import annotations

import base64
from typing import Protocol

from showme.bus import Bus, BusError
from showme.schema.board import Board
from showme.schema.wire import Observe, Observed, Render, Rendered, Reset, ResetDone

ROBOT_TIMEOUT_S = 30.0


class RobotUnavailable(RuntimeError):
    """No robot answered, or it failed: the session waits until one does."""


class RobotClient(Protocol):
    source: str

    def observe(self) -> Board: ...

    def render(self, board: Board) -> bytes: ...

    def reset(self) -> None: ...


class RemoteRobot:
    source = "robotd"

    def __init__(self, bus: Bus, timeout: float = ROBOT_TIMEOUT_S) -> None:
        self.bus = bus
        self.timeout = timeout

    def observe(self) -> Board:
        try:
            return self.bus.expect(
                self.bus.keys.robot("observe"), Observe(), Observed, self.timeout
            ).board
        except BusError as error:
            raise RobotUnavailable(str(error)) from error

    def render(self, board: Board) -> bytes:
        try:
            reply = self.bus.expect(
                self.bus.keys.robot("render"), Render(board=board), Rendered, self.timeout
            )
        except BusError as error:
            raise RobotUnavailable(str(error)) from error
        self.source = reply.source
        return base64.b64decode(reply.png_b64)

    def reset(self) -> None:
        try:
            self.bus.expect(self.bus.keys.robot("reset"), Reset(), ResetDone, self.timeout)
        except BusError as error:
            raise RobotUnavailable(str(error)) from error


class LocalRobot:
    """The symbolic robot inside dialogd: renders flat pictures, observes nothing."""

    source = "symbolic"

    def __init__(self, game: str = "connect4") -> None:
        from showme.robotd.wire_adapter import SymbolicBackend  # launched, not depended on

        self.backend = SymbolicBackend(game)

    def observe(self) -> Board:
        return self.backend.observe()

    def render(self, board: Board) -> bytes:
        return self.backend.render(board)

    def reset(self) -> None:
        self.backend.reset()

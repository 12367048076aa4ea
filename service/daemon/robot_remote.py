"""dialogd's view of robotd over Zenoh: the robot port (`showme.schema.ports.Robot`).

Every verb is a query to robotd; nobody answering, or robotd failing, raises
`RobotUnavailable`, which the engine turns into a paused session rather than a lost turn.
"""

from __future__ import annotations

import base64

from showme.bus import Bus, BusError
from showme.schema.board import Board
from showme.schema.ports import RobotUnavailable
from showme.schema.wire import Observe, Observed, Place, Placed, Render, Rendered, Reset, ResetDone

ROBOT_TIMEOUT_S = 30.0


class RemoteRobot:
    source = "robotd"

    def __init__(self, bus: Bus, timeout: float = ROBOT_TIMEOUT_S) -> None:
        self.bus = bus
        self.timeout = timeout

    def observe(self) -> Board:
        try:
            reply = self.bus.expect(
                self.bus.keys.robot("observe"), Observe(), Observed, self.timeout
            )
        except BusError as error:
            raise RobotUnavailable(str(error)) from error
        self.source = reply.source
        return reply.board

    def place(self, column: int, piece: str, by: str = "hand") -> int | None:
        request = Place(column=column, piece=piece, by="arm" if by == "arm" else "hand")
        try:
            return self.bus.expect(self.bus.keys.robot("place"), request, Placed, self.timeout).row
        except BusError as error:
            raise RobotUnavailable(str(error)) from error

    def render(self, board: Board, game: str = "connect4") -> bytes:
        try:
            reply = self.bus.expect(
                self.bus.keys.robot("render"),
                Render(board=board, game=game),
                Rendered,
                self.timeout,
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

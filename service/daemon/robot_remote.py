"""dialogd's view of robotd over Zenoh: the robot port (`showme.schema.ports.Robot`).

Every verb is a query to robotd; nobody answering, or robotd failing, raises
`RobotUnavailable`, which the engine turns into a paused session rather than a lost turn.
dialogd's lanes share the one robot: its requests go one at a time, as they did from one
worker, so robotd never sees a look at the board between another teacher's discs.
"""

from __future__ import annotations

import base64
import threading
from typing import TypeVar

from pydantic import BaseModel

from showme.bus import Bus, BusError
from showme.schema.board import Board
from showme.schema.ports import RobotUnavailable
from showme.schema.wire import Observe, Observed, Place, Placed, Render, Rendered, Reset, ResetDone

ROBOT_TIMEOUT_S = 30.0
R = TypeVar("R", Observed, Placed, Rendered, ResetDone)


class RemoteRobot:
    source = "robotd"

    def __init__(self, bus: Bus, timeout: float = ROBOT_TIMEOUT_S) -> None:
        self.bus = bus
        self.timeout = timeout
        self._lock = threading.Lock()

    def _ask(self, verb: str, request: BaseModel, kind: type[R]) -> R:
        try:
            with self._lock:
                return self.bus.expect(self.bus.keys.robot(verb), request, kind, self.timeout)
        except BusError as error:
            raise RobotUnavailable(str(error)) from error

    def observe(self) -> Board:
        reply = self._ask("observe", Observe(), Observed)
        self.source = reply.source
        return reply.board

    def place(self, column: int, piece: str, by: str = "hand") -> int | None:
        request = Place(column=column, piece=piece, by="arm" if by == "arm" else "hand")
        return self._ask("place", request, Placed).row

    def render(self, board: Board, game: str = "connect4") -> bytes:
        reply = self._ask("render", Render(board=board, game=game), Rendered)
        self.source = reply.source
        return base64.b64decode(reply.png_b64)

    def reset(self) -> None:
        self._ask("reset", Reset(), ResetDone)

"""The robot daemon: a robot (`showme.schema.ports.Robot`) behind Zenoh queryables, plus
a liveliness token.

It answers observe/place/render/reset and never decides anything about the dialog. One
backend call at a time (PyBullet is not thread-safe), serialised by a lock.
"""

from __future__ import annotations

import argparse
import base64
import logging
import sys
import threading
from collections.abc import Sequence

from pydantic import BaseModel

from showme.bus import Bus, add_bus_options, bus_from_args, wait_for_signal
from showme.robotd.wire_adapter import RobotError, load_backend
from showme.schema.ports import Robot
from showme.schema.wire import (
    ErrorReply,
    Message,
    Observe,
    Observed,
    Place,
    Placed,
    Render,
    Rendered,
    Reset,
    ResetDone,
)

log = logging.getLogger("robotd")


class RobotService:
    """The robot's queryables. A placement for a question the board has not seen yet
    (`Place.board_for`) clears the board first: the board is made ready for a
    demonstration when its first disc comes, not on the path of the question."""

    def __init__(self, backend: Robot) -> None:
        self.backend = backend
        self.lock = threading.Lock()
        self.board_for: str | None = None

    def handle(self, message: Message) -> BaseModel:
        with self.lock:
            try:
                return self._handle(message)
            except (RobotError, ValueError) as error:
                return ErrorReply(code="robot_error", message=str(error))

    def _handle(self, message: Message) -> BaseModel:
        b = self.backend
        if isinstance(message, Observe):
            return Observed(board=b.observe(), source=b.source)
        if isinstance(message, Place):
            if message.board_for is not None and message.board_for != self.board_for:
                b.reset()
                self.board_for = message.board_for
            row = b.place(message.column, message.piece, message.by)
            return Placed(column=message.column, piece=message.piece, row=row)
        if isinstance(message, Render):
            png = base64.b64encode(b.render(message.board, message.game)).decode()
            return Rendered(png_b64=png, source=b.source)
        if isinstance(message, Reset):
            b.reset()
            self.board_for = None
            return ResetDone()
        return ErrorReply(code="malformed", message=f"robotd does not take {message.type}")


def bootstrap(bus: Bus, backend: Robot) -> RobotService:
    service = RobotService(backend)
    for name in ("observe", "place", "render", "reset"):
        bus.serve(bus.keys.robot(name), service.handle)
    bus.declare_alive(bus.keys.alive("robotd"))
    return service


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="robotd", description="the robot daemon over Zenoh")
    add_bus_options(parser)
    parser.add_argument(
        "--symbolic",
        action="store_true",
        help="no simulation: a board in memory and flat 2-D pictures",
    )
    parser.add_argument("--gui", action="store_true", help="PyBullet's window")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="robotd: %(message)s", stream=sys.stderr)
    # A peer unless its file says otherwise: robotd may start before dialogd, and wait.
    mode = None if args.config else "peer"
    bus = bus_from_args(args, mode=mode, who="robotd")  # a bad --config: one line, first
    try:
        backend = load_backend(args.symbolic, args.gui)
        bootstrap(bus, backend)
        log.info("ready (%s robot)", backend.source)
        wait_for_signal()
    finally:
        bus.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Start the daemons as separate processes on loopback, and stop them cleanly.

`showme demo` and `showme teach` use this when nothing is running yet: dialogd listens on
a free loopback port, the others connect to it, multicast scouting stays off. It sits
in the top `showme` package, beside `bus.py`, because the command line and the benchmarks
both start the stack, and the benchmarks must not import the command line that runs them.
"""

from __future__ import annotations

import contextlib
import os
import signal
import socket
import subprocess
import sys
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field

STOP_TIMEOUT_S = 10.0
ROBOTD_ENV = {"MALLOC_ARENA_MAX": os.environ.get("MALLOC_ARENA_MAX", "2")}
"""glibc gives each thread that allocates an arena of its own, and robotd renders and reads
its images on Zenoh's threads, several of them: two arenas keep its peak about 22 MiB
lower for the same work (272 against 294 MiB in `showme bench turn`, one run after the
other; docs/performance.md)."""


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def endpoint(port: int) -> str:
    return f"tcp/127.0.0.1:{port}"


def dialogd_cmd(port: int, *extra: str) -> list[str]:
    return [
        sys.executable,
        "-m",
        "showme.service.daemon.dialogd",
        "--listen",
        endpoint(port),
        *extra,
    ]


def robotd_cmd(port: int, *extra: str) -> list[str]:
    return [sys.executable, "-m", "showme.robotd.cli", "--connect", endpoint(port), *extra]


def showme_cmd(*args: str) -> list[str]:
    return [sys.executable, "-m", "showme.clients.cli", *args]


@dataclass
class Stack:
    port: int
    procs: list[subprocess.Popen[bytes]] = field(default_factory=list)

    @property
    def endpoint(self) -> str:
        return endpoint(self.port)

    def spawn(
        self, cmd: Sequence[str], quiet: bool = True, env: dict[str, str] | None = None
    ) -> subprocess.Popen[bytes]:
        env = {**os.environ, "PYTHONUNBUFFERED": "1", **(env or {})}
        proc = subprocess.Popen(
            list(cmd),
            env=env,
            stdin=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL if quiet else None,
        )
        self.procs.append(proc)
        return proc

    def stop(self, proc: subprocess.Popen[bytes], sig: int = signal.SIGTERM) -> int:
        if proc.poll() is None:
            proc.send_signal(sig)
        try:
            return proc.wait(timeout=STOP_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            proc.kill()
            return proc.wait()

    def stop_all(self) -> None:
        for proc in reversed(self.procs):
            self.stop(proc)


@contextlib.contextmanager
def running_stack(
    *,
    robot: bool = True,
    dialogd_args: Sequence[str] = (),
    robotd_args: Sequence[str] = (),
    quiet: bool = True,
) -> Iterator[Stack]:
    """dialogd (and robotd unless `robot` is False: then dialogd runs --no-robot)."""
    stack = Stack(free_port())
    try:
        extra = list(dialogd_args) if robot else [*dialogd_args, "--no-robot"]
        stack.spawn(dialogd_cmd(stack.port, *extra), quiet)
        if robot:
            stack.spawn(robotd_cmd(stack.port, *robotd_args), quiet, ROBOTD_ENV)
        yield stack
    finally:
        stack.stop_all()

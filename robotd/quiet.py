"""Keep Bullet's native chatter off the terminal.

PyBullet's C++ side prints its build time and URDF warnings straight to file descriptors 1
and 2, where Python's redirections cannot reach; a command printing JSON must not have
them mixed in.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import sys
from collections.abc import Iterator


@contextlib.contextmanager
def quiet_native_output() -> Iterator[None]:
    """Silence what Bullet's C++ prints on descriptors 1 and 2 (its build time, URDF
    warnings), so a command's own output, JSON included, is all that reaches the terminal.
    Failures still surface: PyBullet raises them as Python exceptions."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = {fd: os.dup(fd) for fd in (1, 2)}
    try:
        with open(os.devnull, "wb") as devnull:
            for fd in saved:
                os.dup2(devnull.fileno(), fd)
        yield
    finally:
        ctypes.CDLL(None).fflush(None)  # C's buffered output goes to /dev/null, not later
        for fd, copy in saved.items():
            os.dup2(copy, fd)
            os.close(copy)

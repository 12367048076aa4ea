"""The daemons behind a page: attach to the dialogd that runs, or start dialogd and robotd.

`showme web` and `showme study serve` are one command: with `--connect` or `--config` they
attach to what those name; with neither they attach to a dialogd on the default loopback
endpoint when one listens there, and otherwise start dialogd (on `--db`) and robotd
themselves on a free loopback port, as `showme teach` does (`showme/stack.py`), and
stop them when the page stops.
"""

from __future__ import annotations

import argparse
import contextlib
import socket
import sys
from collections.abc import Iterator

from showme.stack import running_stack

DEFAULT_ENDPOINT = "tcp/127.0.0.1:7447"
ROBOTS = ("pybullet", "symbolic", "none")


def _listening(endpoint: str) -> bool:
    host, _, port = endpoint.split("/", 1)[1].rpartition(":")
    try:
        with socket.create_connection((host, int(port)), timeout=1.0):
            return True
    except OSError:
        return False


@contextlib.contextmanager
def daemons(args: argparse.Namespace, who: str) -> Iterator[str]:
    """Where dialogd is (for people to read); `args.connect` names it on the way in."""
    if args.connect or args.config:
        yield ", ".join(args.connect or []) or str(args.config)
        return
    if _listening(DEFAULT_ENDPOINT):
        args.connect = [DEFAULT_ENDPOINT]
        yield DEFAULT_ENDPOINT
        return
    from showme.service.store import resolve_db_url

    dialogd_args = ["--db", resolve_db_url(args.db)]
    robotd_args = ["--symbolic"] if args.robot == "symbolic" else []
    with running_stack(
        robot=args.robot != "none", dialogd_args=dialogd_args, robotd_args=robotd_args
    ) as stack:
        print(
            f"{who}: nothing listens on {DEFAULT_ENDPOINT}: started dialogd ({dialogd_args[1]})"
            + (f" and robotd ({args.robot})" if args.robot != "none" else "")
            + f" on {stack.endpoint}; they stop with this command",
            file=sys.stderr,
            flush=True,
        )
        args.connect = [stack.endpoint]
        yield stack.endpoint


def add_daemon_options(parser: argparse.ArgumentParser) -> None:
    """For the daemons a page starts when none runs (with --connect or --config, unused)."""
    parser.add_argument(
        "--db",
        help="the store of the dialogd this command starts when none is running (default: "
        "$SHOWME_DB, then the user data dir)",
    )
    parser.add_argument(
        "--robot",
        choices=ROBOTS,
        default="pybullet",
        help="the robotd this command starts beside its dialogd: the PyBullet Baxter "
        "(default), the symbolic board, or none (dialogd --no-robot)",
    )

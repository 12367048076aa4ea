"""`showme web`: the web teacher, one more client of dialogd over Zenoh.

It joins dialogd like any teacher (`--connect`, default loopback 7447; with nothing there
it starts dialogd and robotd itself, `daemons.py`) and serves the page
on `--http HOST:PORT` (default 127.0.0.1:8080). uvicorn runs the ASGI app in this process;
the Zenoh session is opened once and closed on the way out.

Every request's Host and Origin are checked first (`guard.py`). Beyond loopback the page
is refused, as `showme router` refuses, unless it is served over TLS (`--tls-cert`,
`--tls-key`, uvicorn's own) to people who each hold their own access (`showme study
serve`'s links): `showme web` has one identity for every browser, so there it needs
`--trusted-network`, which says that every host that can reach the port is trusted.
"""

from __future__ import annotations

import argparse
import signal
import socket
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from showme.bus import add_bus_options, bus_from_args
from showme.clients.web.daemons import DEFAULT_ENDPOINT, add_daemon_options, daemons
from showme.clients.web.guard import GuardMiddleware, guard_for, is_loopback_host

DEFAULT_HTTP = "127.0.0.1:8080"
GRACEFUL_S = 3
"""How long a stop waits on open pages before closing them: the daemons this command
started are stopped after it, so a tab left open must not hold them up."""


def http_address(text: str) -> tuple[str, int]:
    """HOST:PORT, checked, so that a typo is one line and not a traceback from uvicorn."""
    host, sep, port = text.rpartition(":")
    if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise argparse.ArgumentTypeError(
            f"--http wants HOST:PORT, e.g. {DEFAULT_HTTP}, not {text!r}"
        )
    return host.strip("[]"), int(port)


def _free(host: str, port: int) -> str | None:
    """Why the address cannot be served (in use, unknown host), or None."""
    try:
        with socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET) as probe:
            probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            probe.bind((host, port))
    except OSError as error:
        return f"cannot serve http on {host}:{port}: {error.strerror or error}"
    return None


def exposure_refusal(host: str, port: int, *, tls: bool, participants: bool) -> str | None:
    """Why a page on `host:port` must not be served (None: it may). On loopback, only this
    machine's users reach it; beyond, it needs TLS and an access of each person's own."""
    if is_loopback_host(host):
        return None
    where = f"--http {host}:{port} listens beyond loopback"
    if not tls:
        return f"{where} without TLS"
    if not participants:
        return f"{where} with one identity for every browser (no participant links)"
    return None


def serving_problem(args: argparse.Namespace, participants: bool) -> str | None:
    """What stops `who` from serving as asked, in one line for stderr (None: nothing)."""
    host, port = args.http
    tls = _tls_files(args)
    if isinstance(tls, str):
        return tls
    refusal = (
        None
        if args.trusted_network
        else exposure_refusal(host, port, tls=bool(tls), participants=participants)
    )
    if refusal:
        return (
            f"{refusal}: anyone who reaches it could teach and read every learner; serve it "
            "with --tls-cert/--tls-key and `showme study serve`'s participant links, keep it "
            "on 127.0.0.1, or say --trusted-network if every host that can reach it is trusted"
        )
    try:
        guard_for(host, port, tls=bool(tls), allow_origins=args.allow_origin or ())
    except ValueError as error:
        return str(error)
    return _free(host, port)


def _tls_files(args: argparse.Namespace) -> tuple[Path, Path] | str | None:
    """The certificate and key to serve TLS with, None for plain HTTP, or why neither."""
    cert, key = args.tls_cert, args.tls_key
    if cert is None and key is None:
        return None
    if cert is None or key is None:
        return "--tls-cert and --tls-key go together: give both files, or neither"
    for path in (cert, key):
        if not path.is_file():
            return f"{path}: no such file"
    return cert, key


def serve(
    app: Any, args: argparse.Namespace, on_listening: Callable[[], None] | None = None
) -> None:
    """uvicorn serving `app` behind the guard on `--http`, over TLS when asked; until a signal.
    `on_listening` runs once the socket accepts connections: a link handed out before then
    would be refused."""
    import uvicorn

    class _Server(uvicorn.Server):
        async def startup(self, sockets: list[socket.socket] | None = None) -> None:
            await super().startup(sockets)
            if self.started and on_listening is not None:
                on_listening()

    host, port = args.http
    tls = _tls_files(args)
    files = tls if isinstance(tls, tuple) else None
    guard = guard_for(host, port, tls=files is not None, allow_origins=args.allow_origin or ())
    config = uvicorn.Config(
        GuardMiddleware(app, guard),
        host=host,
        port=port,
        log_level="warning",
        ws="websockets-sansio",
        timeout_graceful_shutdown=GRACEFUL_S,
        ssl_certfile=str(files[0]) if files else None,
        ssl_keyfile=str(files[1]) if files else None,
    )
    # uvicorn stops on SIGTERM or SIGINT and then raises the signal again for the handler
    # it found: Python's default for SIGTERM ends the process at once (SIGINT's prints a
    # traceback), and the daemons this command started (`daemons.py`) and its Zenoh session
    # would be left behind. So a stop ends the command as an exit does, through every
    # `finally` on the way out.
    previous = {sig: signal.signal(sig, _stopped) for sig in (signal.SIGTERM, signal.SIGINT)}
    try:
        _Server(config).run()
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def _stopped(signum: int, _frame: object) -> None:
    raise SystemExit(0)


def page_address(args: argparse.Namespace) -> str:
    host, port = args.http
    scheme = "https" if args.tls_cert else "http"
    return guard_for(host, port, tls=scheme == "https").served


def cmd_web(args: argparse.Namespace) -> int:
    from showme.clients.web.app import build_app
    from showme.clients.web.bridge import WebBridge

    problem = serving_problem(args, participants=False)
    if problem:
        print(f"showme web: {problem}", file=sys.stderr)
        return 2
    with daemons(args, "showme web") as where:
        # A peer, not a client: the page comes up before dialogd does and says that it is
        # away (a client would stop at once with nothing to connect to). One web server a
        # host adds one peer, not the mesh that every teacher as a peer made.
        bus = bus_from_args(args, default_connect=DEFAULT_ENDPOINT, mode="peer", who="showme web")
        try:
            bridge = WebBridge(bus)
            bridge.open()
            print(f"showme web: {page_address(args)}/ (dialogd at {where})", file=sys.stderr,
                  flush=True)  # fmt: skip
            serve(build_app(bridge), args)
        finally:
            bus.close()
    return 0


def add_serving_options(parser: argparse.ArgumentParser) -> None:
    """Where and how a page is served: `showme web` and `showme study serve` take these."""
    parser.add_argument(
        "--http",
        type=http_address,
        default=http_address(DEFAULT_HTTP),
        metavar="HOST:PORT",
        help=f"where the page is served (default {DEFAULT_HTTP})",
    )
    parser.add_argument(
        "--tls-cert", type=Path, metavar="FILE", help="serve HTTPS with this certificate (PEM)"
    )
    parser.add_argument("--tls-key", type=Path, metavar="FILE", help="the certificate's key (PEM)")
    parser.add_argument(
        "--allow-origin",
        action="append",
        metavar="ORIGIN",
        help="a page origin allowed besides the address served (a proxy in front: "
        "https://lab.example.org); requests from any other origin are refused (repeatable)",
    )
    parser.add_argument(
        "--trusted-network",
        action="store_true",
        help="serve beyond loopback without TLS or participant links: only on a network "
        "whose every host is trusted, since anyone who reaches the port can teach",
    )


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    web = sub.add_parser("web", help="teach in a web browser: the page bridges to dialogd")
    add_bus_options(web)
    add_serving_options(web)
    add_daemon_options(web)
    web.set_defaults(run=cmd_web)

"""`showme web`: the web teacher, one more client of dialogd over Zenoh.

It joins dialogd like any teacher (`--connect`, default loopback 7447) and serves the page
on `--http HOST:PORT` (default 127.0.0.1:8080). uvicorn runs the ASGI app in this process;
the Zenoh session is opened once and closed on the way out.
"""

from __future__ import annotations

import argparse
import socket
import sys

from showme.bus import add_bus_options, bus_from_args

DEFAULT_HTTP = "127.0.0.1:8080"
DEFAULT_ENDPOINT = "tcp/127.0.0.1:7447"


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


def cmd_web(args: argparse.Namespace) -> int:
    import uvicorn

    from showme.clients.web.app import build_app
    from showme.clients.web.bridge import WebBridge

    host, port = args.http
    problem = _free(host, port)
    if problem:
        print(f"showme web: {problem}", file=sys.stderr)
        return 2
    # A peer, not a client: the page comes up before dialogd does and says that it is away
    # (a client would stop at once with nothing to connect to). One web server a host adds
    # one peer, not the mesh that every teacher as a peer made.
    bus = bus_from_args(args, default_connect=DEFAULT_ENDPOINT, mode="peer", who="showme web")
    try:
        bridge = WebBridge(bus)
        bridge.open()
        where = ", ".join(args.connect or [DEFAULT_ENDPOINT]) if not args.config else args.config
        print(
            f"showme web: http://{host}:{port}/ (dialogd at {where})", file=sys.stderr, flush=True
        )
        config = uvicorn.Config(
            build_app(bridge), host=host, port=port, log_level="warning", ws="websockets-sansio"
        )
        uvicorn.Server(config).run()
    finally:
        bus.close()
    return 0


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    web = sub.add_parser("web", help="teach in a web browser: the page bridges to dialogd")
    add_bus_options(web)
    web.add_argument(
        "--http",
        type=http_address,
        default=http_address(DEFAULT_HTTP),
        metavar="HOST:PORT",
        help=f"where the page is served (default {DEFAULT_HTTP})",
    )
    web.set_defaults(run=cmd_web)

"""The Zenoh adapter: key expressions + JSON bytes in, schema models out, and back.

Nothing else lives here: no dialog logic, no session opened at import time. It sits in
the top `showme` package, not in `service/`, because dialogd, robotd and the clients all
speak through it and robotd must not import the service. A daemon
builds one `Bus` in its bootstrap from `zenoh_config(...)` and closes it on the way out
(an unclosed Zenoh session keeps the interpreter from exiting).
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import re
import signal
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

from pydantic import BaseModel

from showme.schema.keys import DEFAULT_IDENTITY, Keys
from showme.schema.wire import ErrorReply, Message, WireError, decode, encode

log = logging.getLogger(__name__)
M = TypeVar("M", bound=BaseModel)
LOOPBACK_ANY_PORT = "tcp/127.0.0.1:0"
CLIENT_CONNECT_S = 30.0
"""How long a client waits at open for the listener it connects to."""


class BusError(RuntimeError):
    """A request that got no usable reply: nobody answered, or the reply was an error."""

    def __init__(
        self, message: str, reply: ErrorReply | None = None, *, dropped: bool = False
    ) -> None:
        super().__init__(message)
        self.reply = reply
        self.dropped = dropped
        """No reply, and the query ended long before its timeout: nothing that serves the
        key heard it (none is there, or the router's access control dropped it)."""


def zenoh_config(
    *,
    listen: list[str] | None = None,
    connect: list[str] | None = None,
    config_file: str | None = None,
    mode: str | None = None,
    connect_wait_s: float = CLIENT_CONNECT_S,
) -> Any:
    """A Zenoh config: the file if given (its mode unless `mode` is given), multicast
    scouting off unless the file says otherwise, then the endpoints given here. With no
    file and no `mode`, a process that only connects is a client and one that listens is
    a peer (docs/performance.md, "Many teachers on one host").

    A client has one connection, to the one listener it names (dialogd or a router),
    which routes everything for it, so N teachers make N connections; a peer would listen
    too and gossip would link every pair of peers. A client waits up to `connect_wait_s`
    for that listener when it opens (Zenoh's default is to fail at once) and reconnects by
    itself when the listener comes back; a peer is open at once and connects whenever the
    listener is there."""
    import zenoh

    config = zenoh.Config.from_file(config_file) if config_file else zenoh.Config()
    text = Path(config_file).read_text() if config_file else ""
    if not mode and not config_file:
        mode = "client" if connect and not listen else "peer"
    if mode:
        config.insert_json5("mode", json.dumps(mode))
    if "multicast" not in text:
        config.insert_json5("scouting/multicast/enabled", "false")
    if (listen or not config_file) and mode != "client":
        # A connecting peer listens on loopback too, so gossip can link peers directly.
        config.insert_json5("listen/endpoints", json.dumps(listen or [LOOPBACK_ANY_PORT]))
    if connect:
        config.insert_json5("connect/endpoints", json.dumps(connect))
    if mode == "client" and "timeout_ms" not in text:
        config.insert_json5("connect/timeout_ms", str(round(connect_wait_s * 1000)))
    return config


def _payload(sample_or_query: Any) -> bytes:
    payload = sample_or_query.payload
    return b"" if payload is None else bytes(payload.to_bytes())


class Bus:
    """One open Zenoh session with showme's keys; every method speaks schema models."""

    def __init__(self, session: Any, keys: Keys) -> None:
        self.session = session
        self.keys = keys
        self._held: list[Any] = []

    @classmethod
    def open(cls, config: Any, keys: Keys | None = None) -> Bus:
        import zenoh

        return cls(zenoh.open(config), keys or Keys())

    @property
    def zid(self) -> str:
        return str(self.session.info.zid())

    def serve(self, key: str, handle: Callable[[Message], BaseModel]) -> None:
        """Answer queries on `key` from the Zenoh thread: decode, `handle`, reply. A
        payload that does not decode gets an ErrorReply and never reaches `handle`."""

        def on_query(query: Any) -> None:
            try:
                reply: BaseModel = handle(decode(_payload(query)))
            except WireError as error:
                log.warning("malformed payload on %s: %s", key, error)
                reply = ErrorReply(code="malformed", message=str(error))
            except Exception as error:  # a bug must not kill the Zenoh thread
                log.exception("handler on %s failed", key)
                reply = ErrorReply(code="internal", message=f"{type(error).__name__}: {error}")
            query.reply(query.key_expr, encode(reply))

        self._held.append(self.session.declare_queryable(key, on_query))

    def serve_raw(self, key: str, on_query: Callable[[Any], None]) -> None:
        """A queryable whose queries are handled later (the reply sent from another thread)."""
        self._held.append(self.session.declare_queryable(key, on_query))

    def request(self, key: str, message: BaseModel, timeout: float = 10.0) -> Message:
        """One query, its first reply decoded; `BusError` when none comes or it is an error.
        Zenoh ends a query at once when nothing that serves the key can hear it, so a query
        that ends early without a reply was dropped (`BusError.dropped`), not unanswered."""
        started = time.monotonic()
        for reply in self.session.get(key, payload=encode(message), timeout=timeout):
            if reply.ok is None:
                raise BusError(f"{key}: {_payload(reply.err)!r}")
            answer = decode(_payload(reply.ok))
            if isinstance(answer, ErrorReply):
                raise BusError(f"{key}: {answer.code}: {answer.message}", answer)
            return answer
        if time.monotonic() - started < timeout / 2:
            unheard = f"{key}: nobody answered (nothing that serves it heard it)"
            raise BusError(unheard, dropped=True)
        raise BusError(f"{key}: nobody answered within {timeout:g} s")

    def expect(self, key: str, message: BaseModel, kind: type[M], timeout: float = 10.0) -> M:
        answer = self.request(key, message, timeout)
        if not isinstance(answer, kind):
            raise BusError(f"{key}: expected {kind.__name__}, got {answer.type}")
        return answer

    def publish(self, key: str, message: BaseModel) -> None:
        self.session.put(key, encode(message))

    def subscribe(self, key: str, handle: Callable[[str, Message], None]) -> None:
        """Deliver each decodable sample on `key` to `handle(key, message)`; log the rest."""

        def on_sample(sample: Any) -> None:
            try:
                message = decode(_payload(sample))
            except WireError as error:
                log.warning("malformed sample on %s: %s", sample.key_expr, error)
                return
            handle(str(sample.key_expr), message)

        self._held.append(self.session.declare_subscriber(key, on_sample))

    def declare_alive(self, key: str) -> None:
        self._held.append(self.session.liveliness().declare_token(key))

    def watch_alive(self, key: str, handle: Callable[[str, bool], None]) -> None:
        """`handle(key, True)` when a token under `key` appears (also those already
        there), `handle(key, False)` when its process goes away."""
        import zenoh

        def on_sample(sample: Any) -> None:
            handle(str(sample.key_expr), sample.kind == zenoh.SampleKind.PUT)

        self._held.append(
            self.session.liveliness().declare_subscriber(key, on_sample, history=True)
        )

    def is_alive(self, key: str, timeout: float = 2.0) -> bool:
        return any(r.ok is not None for r in self.session.liveliness().get(key, timeout=timeout))

    def close(self) -> None:
        for entity in reversed(self._held):
            try:
                entity.undeclare()
            except Exception:  # already gone with the session
                log.debug("undeclare failed", exc_info=True)
        self._held.clear()
        self.session.close()


def add_bus_options(parser: argparse.ArgumentParser) -> None:
    """The options every daemon and client takes."""
    parser.add_argument("--listen", action="append", help="Zenoh endpoint to listen on")
    parser.add_argument("--connect", action="append", help="Zenoh endpoint to connect to")
    parser.add_argument("--config", help="a Zenoh JSON5 config file")
    parser.add_argument("--prefix", default="showme", help="key expression prefix")
    parser.add_argument(
        "--identity",
        default=os.environ.get("SHOWME_IDENTITY", DEFAULT_IDENTITY),
        help="who this process is on the wire: under the TLS router, the common name of its "
        "certificate (default: $SHOWME_IDENTITY, then 'local', for one trusted host)",
    )


def first_line(error: Exception) -> str:
    """Zenoh's reason for an error on one line, without the Rust source location it
    appends; a JSON5 syntax error (several lines, a caret under the place) becomes
    `line L, column C: expected ...`."""
    lines = [line.strip() for line in str(error).splitlines() if line.strip()]
    where = next((line[3:].strip() for line in lines if line.startswith("-->")), None)
    said = next((line[2:].strip() for line in lines if line.startswith("= ")), None)
    text = (said or (lines[0] if lines else type(error).__name__)).split(" at /")[0]
    if where and ":" in where:
        row, column = where.split(":", 1)
        text = f"line {row}, column {column}: {text}"
    return text


def bus_from_args(
    args: argparse.Namespace,
    default_listen: str | None = None,
    default_connect: str | None = None,
    mode: str | None = None,
    who: str = "showme",
) -> Bus:
    """The bus a command line asks for; with no endpoint and no file, the defaults. A
    `--config` Zenoh refuses (missing, not JSON5, an unknown field, an endpoint it cannot
    open) ends the command with one line naming the file and Zenoh's reason (exit 2), and so
    does a `--listen` endpoint Zenoh cannot bind (a port in use); a client whose listener
    is not there within its `--wait` (30 s without one), in one line too (exit 1)."""
    given = args.listen or args.connect or args.config
    listen = args.listen or ([default_listen] if default_listen and not given else None)
    connect = args.connect or ([default_connect] if default_connect and not given else None)
    keys = Keys(args.prefix, getattr(args, "identity", DEFAULT_IDENTITY))
    wait_s = float(getattr(args, "wait", CLIENT_CONNECT_S))
    try:
        config = zenoh_config(listen=listen, connect=connect, config_file=args.config,
                              mode=mode, connect_wait_s=wait_s)  # fmt: skip
        return Bus.open(config, keys)
    except Exception as error:
        if args.config:
            print(f"{who}: --config {args.config}: {first_line(error)}", file=sys.stderr)
            raise SystemExit(2) from None
        if connect and not listen and mode in (None, "client"):
            where = ", ".join(connect)
            print(
                f"{who}: dialogd at {where} is not running (nothing listens there; waited "
                f"{wait_s:g} s): start it with `dialogd --listen {where}` (or the router first), "
                "or leave --connect out and `showme teach` starts its own",
                file=sys.stderr,
            )
            raise SystemExit(1) from None
        if not listen:
            raise
        # An endpoint in use or not ours to bind: the user's to change.
        reason = first_line(error)
        said = re.search(r"([^:\[\]]+) \(os error \d+\)", reason)  # the OS's own words
        reason = said.group(1).strip().lower() if said else reason
        print(f"{who}: --listen {' '.join(listen)}: {reason}", file=sys.stderr)
        raise SystemExit(2) from None


def wait_alive(bus: Bus, key: str, timeout: float) -> bool:
    """Whether a liveliness token under `key` shows up within `timeout` seconds."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if bus.is_alive(key, timeout=0.5):
            return True
        time.sleep(0.2)
    return False


def wait_for_signal(stop: threading.Event | None = None) -> None:
    """Block until SIGTERM or SIGINT (or `stop`), so the caller closes its session cleanly."""
    stop = stop or threading.Event()
    for sig in (signal.SIGTERM, signal.SIGINT):
        signal.signal(sig, lambda *_: stop.set())
    while not stop.wait(3600):
        pass

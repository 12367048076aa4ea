"""Who may talk to the web server: the Host and Origin of every request, checked first.

A browser lets any page it shows open a WebSocket to any address and post to it; only the
`Origin` header says which page did. And a DNS name that an attacker points at 127.0.0.1
(DNS rebinding) makes the browser send its own name as `Host`. So every HTTP request and
every WebSocket handshake must name this server as its `Host`, and, when it carries an
`Origin` (a browser's always does), come from this server's own address or from one the
operator allowed (`--allow-origin`). Anything else is refused before the app sees it: a 403
with one line saying why, and nothing reaches dialogd. A client that sends no `Origin` is
not a page in a browser (a script, `websockets`), and cannot be a page's forgery.
"""

from __future__ import annotations

import ipaddress
import socket
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any
from urllib.parse import urlsplit

ASGIApp = Any
LOOPBACK_NAMES = ("127.0.0.1", "localhost", "[::1]")
WILDCARDS = ("0.0.0.0", "::", "")


def is_loopback_host(host: str) -> bool:
    """Whether `host` (a name or an address, IPv6 with or without brackets) is this machine
    alone: `localhost` or a loopback address. A DNS name may resolve anywhere: not loopback."""
    host = host.strip("[]")
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def _bracketed(host: str) -> str:
    return f"[{host}]" if ":" in host and not host.startswith("[") else host


def origin_of(url: str) -> str | None:
    """`scheme://host[:port]` of an origin or address, lower case; None if it is not one."""
    parts = urlsplit(url.strip())
    if parts.scheme not in ("http", "https") or not parts.hostname:
        return None
    try:
        port = parts.port
    except ValueError:
        return None
    host = _bracketed(parts.hostname.lower())
    default = 443 if parts.scheme == "https" else 80
    return (
        f"{parts.scheme}://{host}" if port in (None, default) else f"{parts.scheme}://{host}:{port}"
    )


@dataclass(frozen=True)
class Guard:
    """The Host values and Origins this server answers; everything else is refused."""

    hosts: frozenset[str]
    origins: frozenset[str]
    served: str
    """The address printed for people (`http://127.0.0.1:8080`), named in refusals."""

    def refusal(self, host: str | None, origin: str | None) -> str | None:
        """Why a request with these headers is refused (None: it is not)."""
        if host is None or host.lower() not in self.hosts:
            return (
                f"refused: Host {host!r} is not this server ({self.served}); open "
                f"{self.served}/ (a name that points here is not enough: DNS rebinding)"
            )
        if origin is not None and origin_of(origin) not in self.origins:
            return (
                f"refused: a page from {origin} may not use this server ({self.served}); "
                "start it with --allow-origin ORIGIN to allow that page"
            )
        return None


def guard_for(host: str, port: int, *, tls: bool, allow_origins: Iterable[str] = ()) -> Guard:
    """The guard of a server bound to `host:port`: the names of the address served (every
    loopback name for a loopback address; for a wildcard, this machine's names and
    addresses too), and the hosts of the allowed origins."""
    scheme = "https" if tls else "http"
    names = {_bracketed(host.lower())} if host not in WILDCARDS else set()
    if host in WILDCARDS or is_loopback_host(host):
        names.update(LOOPBACK_NAMES)
    if host in WILDCARDS:
        names.update(_own_names())
    allowed, proxied = set(), set()
    for given in allow_origins:
        origin = origin_of(given)
        if origin is None:
            example = "https://lab.example.org"
            raise ValueError(f"--allow-origin wants an origin like {example}, not {given!r}")
        allowed.add(origin)
        proxied.update(_host_forms(origin))
    hosts = {f"{n}:{port}" for n in names} | proxied
    if port == (443 if tls else 80):
        hosts.update(names)
    origins = {origin_of(f"{scheme}://{h}") for h in hosts} | allowed
    shown = _bracketed(host) if host not in WILDCARDS else "127.0.0.1"
    return Guard(
        hosts=frozenset(h for h in hosts if h),
        origins=frozenset(o for o in origins if o),
        served=f"{scheme}://{shown}:{port}",
    )


def _host_forms(origin: str) -> set[str]:
    """The Host values a request to `origin` carries (a proxy in front passes its own)."""
    parts = urlsplit(origin)
    host = _bracketed(parts.hostname or "")
    default = 443 if parts.scheme == "https" else 80
    port = parts.port or default
    return {f"{host}:{port}", host} if port == default else {f"{host}:{port}"}


def _own_names() -> set[str]:
    """This machine's name and the addresses it resolves to, for a server on every address."""
    name = socket.gethostname().lower()
    found = {name, socket.getfqdn().lower()}
    try:
        for info in socket.getaddrinfo(name, None):
            found.add(_bracketed(str(info[4][0])))
    except OSError:
        pass
    return found


def _header(scope: dict[str, Any], name: bytes) -> str | None:
    for key, value in scope.get("headers", []):
        if key.lower() == name:
            return str(value.decode("latin-1"))
    return None


class GuardMiddleware:
    """ASGI middleware: a request whose Host or Origin the guard refuses gets a 403 and one
    line, and never reaches the app (a WebSocket is refused at its handshake)."""

    def __init__(self, app: ASGIApp, guard: Guard) -> None:
        self.app = app
        self.guard = guard

    async def __call__(self, scope: dict[str, Any], receive: Any, send: Any) -> None:
        if scope["type"] not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return
        refusal = self.guard.refusal(_header(scope, b"host"), _header(scope, b"origin"))
        if refusal is None:
            await self.app(scope, receive, send)
            return
        body = (refusal + "\n").encode()
        headers = [(b"content-type", b"text/plain; charset=utf-8"),
                   (b"content-length", str(len(body)).encode())]  # fmt: skip
        if scope["type"] == "http":
            await send({"type": "http.response.start", "status": 403, "headers": headers})
            await send({"type": "http.response.body", "body": body})
            return
        await receive()  # websocket.connect
        if "websocket.http.response" in scope.get("extensions", {}):
            await send({"type": "websocket.http.response.start", "status": 403, "headers": headers})
            await send({"type": "websocket.http.response.body", "body": body})
        else:
            await send({"type": "websocket.close", "code": 1008, "reason": refusal[:120]})

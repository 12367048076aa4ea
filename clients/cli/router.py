"""`showme router`: the Zenoh router of a deployment on several hosts, and what it refuses.

Under the router, an identity is only as true as the certificate behind it: over plain TCP
anyone who reaches the port may say `--identity teacher-ada` and act as her. So a router
that listens beyond loopback must speak TLS with client certificates and run the access
control (deploy/zenoh/router.json5, written per teacher by deploy/certs/make-certs.sh);
otherwise it refuses to start, in one line, unless `--trusted-network` says that every
host that can reach it is trusted (then identities are names, not proof). On loopback
alone, plain TCP is what one trusted host needs and is accepted as it is.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from showme.bus import Bus, first_line, wait_for_signal, zenoh_config
from showme.clients.web.guard import is_loopback_host
from showme.schema.keys import Keys

DEFAULT_LISTEN = "tcp/127.0.0.1:7447"
LOCAL_PROTOCOLS = ("unixsock-stream", "unixpipe", "vsock")


def host_of(endpoint: str) -> str:
    """The address part of a Zenoh endpoint (`tls/10.0.0.2:7447#iface=eth0` -> `10.0.0.2`)."""
    address = endpoint.split("/", 1)[-1].split("#", 1)[0].split("?", 1)[0]
    if address.startswith("["):
        return address[: address.find("]") + 1] if "]" in address else address
    return address.rsplit(":", 1)[0] if ":" in address else address


def on_loopback(endpoint: str) -> bool:
    protocol = endpoint.split("/", 1)[0]
    if protocol in LOCAL_PROTOCOLS:
        return True
    return is_loopback_host(host_of(endpoint))


def router_refusal(endpoints: list[str], mtls: bool, acl: bool) -> str | None:
    """Why a router listening on `endpoints` must not start (None: it may). Beyond loopback
    every endpoint must be TLS, with client certificates required and the ACL on."""
    beyond = [e for e in endpoints if not on_loopback(e)]
    if not beyond:
        return None
    plain = [e for e in beyond if not e.startswith("tls/")]
    if plain:
        return f"{plain[0]} listens beyond loopback without TLS"
    if not mtls:
        return f"{beyond[0]} listens beyond loopback without client certificates (enable_mtls)"
    if not acl:
        return f"{beyond[0]} listens beyond loopback without access control"
    return None


def listen_endpoints(config: Any) -> list[str]:
    """The endpoints a Zenoh config makes a router listen on (a list, or one per mode)."""
    value = json.loads(config.get_json("listen/endpoints"))
    if isinstance(value, dict):
        value = value.get("router", [])
    return [str(e) for e in value]


def config_refusal(config: Any) -> str | None:
    mtls = json.loads(config.get_json("transport/link/tls/enable_mtls")) is True
    acl = json.loads(config.get_json("access_control/enabled")) is True
    return router_refusal(listen_endpoints(config), mtls, acl)


def _refuse(reason: str) -> int:
    print(f"showme router: {reason}", file=sys.stderr)
    return 2


def cmd_router(args: argparse.Namespace) -> int:
    """A Zenoh router in this process: the meeting point of a multi-host deployment."""
    given = args.listen or args.config
    listen = args.listen or ([DEFAULT_LISTEN] if not given else None)
    try:
        config = zenoh_config(
            listen=listen, connect=args.connect, config_file=args.config, mode="router"
        )
    except Exception as error:  # zenoh's own reason: a missing file, an unknown field
        return _refuse(f"{args.config}: {first_line(error)}")
    refusal = None if args.trusted_network else config_refusal(config)
    if refusal:
        return _refuse(
            f"{refusal}: anyone who reaches it could act as any identity; use --config with a "
            "TLS router config (deploy/zenoh/router.json5 via deploy/certs/make-certs.sh), or "
            "--trusted-network if every host on it is trusted"
        )
    try:
        bus = Bus.open(config, Keys(args.prefix, args.identity))
    except Exception as error:  # a port taken, a certificate that cannot be read
        return _refuse(f"cannot start: {first_line(error)}")
    print(f"showme router {bus.zid} up", file=sys.stderr, flush=True)
    try:
        wait_for_signal()
    finally:
        bus.close()
    return 0


def add_router_command(sub: Any, add_bus_options: Any) -> None:
    router = sub.add_parser(
        "router",
        help="a Zenoh router for a deployment on several hosts",
        description="A Zenoh router (default: plain TCP on loopback, for one host). Beyond "
        "loopback it must speak TLS with client certificates and run the ACL "
        "(--config deploy/zenoh/router.json5 as written by deploy/certs/make-certs.sh).",
    )
    add_bus_options(router)
    router.add_argument(
        "--trusted-network",
        action="store_true",
        help="listen beyond loopback over plain TCP or without the ACL: only on a network "
        "whose every host is trusted, since there an identity is a name anyone can claim",
    )
    router.set_defaults(run=cmd_router)

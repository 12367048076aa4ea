"""The multi-host deployment on loopback, as the deployment tests set it up: a router with
TLS, client certificates and the ACL written by deploy/certs/make-certs.sh for two teachers;
dialogd, robotd and teachers as its clients, each with its own certificate and identity."""

from __future__ import annotations

import json
import shutil
import socket
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import Processes, until

from showme.bus import Bus, BusError, zenoh_config
from showme.clients.presentation.session_report import describe
from showme.clients.simulated.sessions import PAPER_DEMONSTRATIONS, run_session
from showme.schema.keys import Keys
from showme.schema.wire import Message
from showme.stack import showme_cmd

DEPLOY = Path(__file__).resolve().parents[2] / "deploy"
TEACHERS = ("teacher-ada", "teacher-bob")
DENIED_S = 3.0
"""How long a request the ACL drops is waited for: long enough for any reply to arrive."""

NEEDS_OPENSSL = pytest.mark.skipif(
    shutil.which("openssl") is None, reason="needs openssl for the certificates"
)


def listening(port: int) -> bool:
    with socket.socket() as s:
        return s.connect_ex(("127.0.0.1", port)) == 0


def deployment_configs(tmp: Path, port: int, acl: bool = True) -> dict[str, Path]:
    """What make-certs.sh writes for two teachers, moved to a free port on loopback."""
    certs = tmp / "certs"
    subprocess.run(
        ["sh", str(DEPLOY / "certs/make-certs.sh"), str(certs), "localhost", *TEACHERS],
        check=True,
        capture_output=True,
        timeout=120,
    )
    out = {}
    for source in certs.glob("*.json5"):
        text = (
            source.read_text()
            .replace("tls/0.0.0.0:7447", f"tls/127.0.0.1:{port}")
            .replace("tls/localhost:7447", f"tls/localhost:{port}")
        )
        if not acl:
            text = text.replace(
                "enabled: true,\n    default_permission", "enabled: false,\n    default_permission"
            )
        (tmp / source.name).write_text(text)
        out[source.stem.removesuffix("-client")] = tmp / source.name
    return out


def start_router(procs: Processes, config: dict[str, Path]) -> None:
    procs.start("router", showme_cmd("router", "--config", str(config["router"])))
    until(lambda: listening(procs.port), what="the router")


def start_dialogd(procs: Processes, config: dict[str, Path], *extra: str) -> None:
    cmd = [sys.executable, "-m", "showme.service.daemon.dialogd", "--db", "memory:"]
    procs.start("dialogd", [*cmd, "--config", str(config["dialogd"]), *extra])


def start_robotd(procs: Processes, config: dict[str, Path], cert: str = "robotd") -> None:
    cmd = [sys.executable, "-m", "showme.robotd.cli", "--symbolic"]
    procs.start(f"robotd-{cert}", [*cmd, "--config", str(config[cert])])


def start_all(procs: Processes, config: dict[str, Path]) -> None:
    start_router(procs, config)
    start_dialogd(procs, config)
    start_robotd(procs, config)


def bus_as(config: dict[str, Path], who: str, identity: str | None = None) -> Bus:
    return Bus.open(zenoh_config(config_file=str(config[who])), Keys(identity=identity or who))


def paper_session(config: dict[str, Path], teacher: str, learner: str, timeout: float = 60) -> None:
    out = subprocess.run(
        showme_cmd(
            "simteacher",
            "--config",
            str(config[teacher]),
            "--identity",
            teacher,
            "--learner",
            learner,
            "--policy",
            "scripted",
            "--script",
            "paper",
            "--json",
            "--wait-robot",
            "10",
        ),
        capture_output=True,
        check=True,
        timeout=timeout,
    ).stdout
    expected = describe(run_session("connect4", "scripted", 0, script=PAPER_DEMONSTRATIONS))
    assert json.loads(out) == json.loads(json.dumps(expected))


def refused_by_acl(bus: Bus, key: str, message: Message) -> bool:
    """Whether a request gets no reply at all: the router dropped it, nobody saw it."""
    try:
        bus.request(key, message, timeout=DENIED_S)
    except BusError as error:
        return error.reply is None and "nobody answered" in str(error)
    return False


def refused_with(bus: Bus, command: str, message: Message) -> str:
    """The error code dialogd answers a request on this identity's own key with."""
    with pytest.raises(BusError) as raised:
        bus.request(bus.keys.dialogd(command), message, timeout=10)
    assert raised.value.reply is not None, str(raised.value)
    return raised.value.reply.code

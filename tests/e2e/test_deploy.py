"""The multi-host deployment on loopback: a router with TLS, client certificates and ACL;
dialogd, robotd and a teacher as its clients; the teacher refused what is not its own."""

from __future__ import annotations

import json
import shutil
import socket
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import Processes, until

from showme.bus import Bus, BusError, wait_alive, zenoh_config
from showme.clients.cli.stack import showme_cmd
from showme.clients.presentation.session_report import describe
from showme.clients.simulated.sessions import PAPER_DEMONSTRATIONS, run_session
from showme.schema.wire import Observe, Place

DEPLOY = Path(__file__).resolve().parents[2] / "deploy"


def _listening(port: int) -> bool:
    with socket.socket() as s:
        return s.connect_ex(("127.0.0.1", port)) == 0


def _configs(tmp: Path, port: int, acl: bool = True) -> dict[str, Path]:
    certs = tmp / "certs"
    subprocess.run(
        ["sh", str(DEPLOY / "certs/make-certs.sh"), str(certs), "localhost"],
        check=True,
        capture_output=True,
        timeout=60,
    )
    out = {}
    for source in (DEPLOY / "zenoh").glob("*.json5"):
        text = (
            source.read_text()
            .replace("/etc/showme/certs", str(certs))
            .replace("tls/0.0.0.0:7447", f"tls/127.0.0.1:{port}")
            .replace("tls/showme-router:7447", f"tls/localhost:{port}")
        )
        if not acl:
            text = text.replace(
                "enabled: true,\n    default_permission", "enabled: false,\n    default_permission"
            )
        (tmp / source.name).write_text(text)
        out[source.stem] = tmp / source.name
    return out


NEEDS_OPENSSL = pytest.mark.skipif(
    shutil.which("openssl") is None, reason="needs openssl for the certificates"
)


def _start(procs: Processes, config: dict[str, Path]) -> None:
    procs.start("router", showme_cmd("router", "--config", str(config["router"])))
    until(lambda: _listening(procs.port), what="the router")
    procs.start(
        "dialogd",
        [
            sys.executable,
            "-m",
            "showme.service.daemon.dialogd",
            "--db",
            "memory:",
            "--config",
            str(config["dialogd-client"]),
        ],
    )
    procs.start(
        "robotd",
        [
            sys.executable,
            "-m",
            "showme.robotd.cli",
            "--symbolic",
            "--config",
            str(config["robotd-client"]),
        ],
    )


def _session(config: dict[str, Path], timeout: float = 30) -> None:
    out = subprocess.run(
        showme_cmd(
            "simteacher",
            "--config",
            str(config["teacher-client"]),
            "--learner",
            "t",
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


@NEEDS_OPENSSL
def test_acl_refuses_a_teacher_the_robots_camera(procs: Processes, tmp_path: Path) -> None:
    config = _configs(tmp_path, procs.port)
    _start(procs, config)
    teacher = Bus.open(zenoh_config(config_file=str(config["teacher-client"])))
    try:
        assert wait_alive(teacher, teacher.keys.alive("robotd"), 20)
        assert teacher.request(teacher.keys.robot("place"), Place(column=0, piece="Y"))
        with pytest.raises(BusError):  # a teacher may not look through the robot's camera
            teacher.request(teacher.keys.robot("observe"), Observe(), timeout=2)
    finally:
        teacher.close()


@NEEDS_OPENSSL
@pytest.mark.parametrize("acl", [True, False], ids=["acl", "no-acl"])
def test_a_session_through_the_tls_router(procs: Processes, tmp_path: Path, acl: bool) -> None:
    config = _configs(tmp_path, procs.port, acl=acl)
    _start(procs, config)
    _session(config)

"""The multi-host deployment on loopback (deployment.py sets it up): a whole session through
the TLS router for teacher-ada, with and without the ACL; what the router refuses outright
(a teacher at the robot's camera, clients without a certificate of this CA, plain TCP
beyond loopback); and the third-party example teacher through it."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import Processes
from deployment import (
    DEPLOY,
    NEEDS_OPENSSL,
    bus_as,
    deployment_configs,
    paper_session,
    refused_by_acl,
    start_all,
    start_dialogd,
    start_router,
)

from showme.bus import Bus, wait_alive, zenoh_config
from showme.clients.web.answering import Refused
from showme.clients.web.bridge import WebBridge
from showme.schema.keys import Keys
from showme.schema.wire import (
    Observe,
    Place,
    Reset,
)
from showme.stack import showme_cmd


@NEEDS_OPENSSL
def test_acl_refuses_a_teacher_the_robots_camera_and_board(
    procs: Processes, tmp_path: Path
) -> None:
    config = deployment_configs(tmp_path, procs.port)
    start_all(procs, config)
    teacher = bus_as(config, "teacher-ada")
    try:
        assert wait_alive(teacher, teacher.keys.alive("robotd"), 20)
        # a teacher may neither look through the robot's camera nor command its board: the
        # hand goes through dialogd, which lends the board to one demonstration at a time
        assert refused_by_acl(teacher, teacher.keys.robot("observe"), Observe())
        assert refused_by_acl(teacher, teacher.keys.robot("place"), Place(column=0, piece="Y"))
        assert refused_by_acl(teacher, teacher.keys.robot("reset"), Reset())
    finally:
        teacher.close()


@NEEDS_OPENSSL
@pytest.mark.parametrize("acl", [True, False], ids=["acl", "no-acl"])
def test_a_session_through_the_tls_router(procs: Processes, tmp_path: Path, acl: bool) -> None:
    config = deployment_configs(tmp_path, procs.port, acl=acl)
    start_all(procs, config)
    paper_session(config, "teacher-ada", "t")


@NEEDS_OPENSSL
def test_a_client_without_a_certificate_of_this_ca_is_refused(
    procs: Processes, tmp_path: Path
) -> None:
    config = deployment_configs(tmp_path, procs.port)
    start_router(procs, config)
    start_dialogd(procs, config)
    text = config["teacher-ada"].read_text()
    no_cert = tmp_path / "no-cert.json5"
    no_cert.write_text(
        "\n".join(
            line
            for line in text.splitlines()
            if "connect_certificate" not in line and "connect_private_key" not in line
        )
    )
    other_ca = tmp_path / "other"
    subprocess.run(
        ["sh", str(DEPLOY / "certs/make-certs.sh"), str(other_ca), "localhost", "teacher-ada"],
        check=True,
        capture_output=True,
        timeout=120,
    )
    stranger = tmp_path / "stranger.json5"
    stranger.write_text(text.replace(f"{tmp_path}/certs/teacher-ada", f"{other_ca}/teacher-ada"))
    plain = zenoh_config(connect=[f"tcp/127.0.0.1:{procs.port}"], mode="client")
    for config_of_a_stranger in (
        zenoh_config(config_file=str(no_cert)),
        zenoh_config(config_file=str(stranger)),
        plain,
    ):
        with pytest.raises(Exception, match="Unable to connect"):
            Bus.open(config_of_a_stranger, Keys(identity="teacher-ada")).close()
    ada = bus_as(config, "teacher-ada")  # the same config with ada's own certificate gets in
    try:
        assert wait_alive(ada, ada.keys.alive("dialogd"), 20)
    finally:
        ada.close()


def test_a_plain_router_beyond_loopback_refuses_to_start(tmp_path: Path) -> None:
    for argv in (
        ["--listen", "tcp/0.0.0.0:0"],
        ["--config", str(DEPLOY / "zenoh/one-host.json5"), "--listen", "tcp/[::]:0"],
    ):
        out = subprocess.run(
            showme_cmd("router", *argv), capture_output=True, text=True, timeout=30
        )
        assert out.returncode == 2
        assert out.stderr.count("\n") == 1 and "listens beyond loopback without TLS" in out.stderr
        assert "Traceback" not in out.stderr


@NEEDS_OPENSSL
def test_the_minimal_teacher_through_the_tls_router(procs: Processes, tmp_path: Path) -> None:
    """The third-party example, with ada's client config and identity, to a finished session."""
    config = deployment_configs(tmp_path, procs.port)
    start_router(procs, config)
    start_dialogd(procs, config, "--no-robot")
    example = Path(__file__).resolve().parents[2] / "examples" / "minimal_teacher.py"
    cmd = [sys.executable, str(example), "--config", str(config["teacher-ada"])]
    run = subprocess.run(
        [*cmd, "--identity", "teacher-ada", "--learner", "ada-min"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout)["status"] == "finished"
    wrong = subprocess.run(  # ada's certificate under bob's name gets nothing of bob's
        [*cmd, "--identity", "teacher-bob", "--learner", "bob-min"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert wrong.returncode == 1 and "nobody answered" in wrong.stderr


@NEEDS_OPENSSL
@pytest.mark.parametrize("name", ["bad/name", "-ada", "a*", "x" * 65, "dialogd", "router"])
def test_make_certs_refuses_a_teacher_name_that_is_no_identity(tmp_path: Path, name: str) -> None:
    out = subprocess.run(
        ["sh", str(DEPLOY / "certs/make-certs.sh"), str(tmp_path / "c"), "localhost", name],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert out.returncode == 2
    assert out.stderr.count("\n") == 1 and "make-certs.sh:" in out.stderr
    assert not (tmp_path / "c").exists()  # refused before anything is written


def test_a_router_config_that_zenoh_refuses_is_one_line(tmp_path: Path) -> None:
    bogus = tmp_path / "bogus.json5"
    bogus.write_text('{ mode: "router", bogus: 1 }')
    for config in (tmp_path / "missing.json5", bogus):
        out = subprocess.run(
            showme_cmd("router", "--config", str(config)),
            capture_output=True,
            text=True,
            timeout=30,
        )
        assert out.returncode == 2 and out.stderr.count("\n") == 1, out.stderr
        assert out.stderr.startswith(f"showme router: {config}: ")


@NEEDS_OPENSSL
def test_a_wrong_identity_is_told_at_once(procs: Processes, tmp_path: Path) -> None:
    """Ada's certificate under bob's name: the router drops every request on bob's keys at
    once, and each client says so at once in one line with the hint, instead of waiting
    for a command's timeout (or, playing, for a dialogd that is there all along)."""
    config = deployment_configs(tmp_path, procs.port)
    start_router(procs, config)
    start_dialogd(procs, config, "--no-robot")
    as_bob = ["--config", str(config["teacher-ada"]), "--identity", "teacher-bob"]
    for argv in (
        ["simteacher", *as_bob, "--learner", "bob1", "--game", "tictactoe", "--json"],
        ["play", *as_bob, "--learner", "bob1", "--game", "tictactoe", "--opponent", "terminal"],
    ):
        started = time.monotonic()
        out = subprocess.run(
            showme_cmd(*argv), capture_output=True, text=True, timeout=60, stdin=subprocess.DEVNULL
        )
        took = time.monotonic() - started
        assert out.returncode != 0 and out.stderr.count("\n") == 1, (argv[0], out.stderr)
        assert "--identity teacher-bob must be the common name of your certificate" in out.stderr
        assert "within 30 s" not in out.stderr and took < 20, (argv[0], took)
    bob = bus_as(config, "teacher-ada", identity="teacher-bob")  # the web server's bridge
    try:
        assert wait_alive(bob, bob.keys.alive("dialogd"), 20)
        started = time.monotonic()
        with pytest.raises(Refused, match="--identity teacher-bob must be the common name"):
            WebBridge(bob).sessions()
        assert time.monotonic() - started < 10
    finally:
        bob.close()

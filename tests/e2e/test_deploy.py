"""The multi-host deployment on loopback: a router with TLS, client certificates and the
ACL written by deploy/certs/make-certs.sh for two teachers; dialogd, robotd and the
teachers as its clients, each with its own certificate and `--identity`. What one identity
may not do is tried for real and must change nothing; what it may do must still work."""

from __future__ import annotations

import json
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import Processes, until

from showme.bus import Bus, BusError, wait_alive, zenoh_config
from showme.clients.cli.stack import showme_cmd
from showme.clients.presentation.session_report import describe
from showme.clients.simulated.sessions import PAPER_DEMONSTRATIONS, run_session
from showme.clients.simulated.teacher import SimulatedTeacher
from showme.schema.game import game_spec
from showme.schema.keys import Keys
from showme.schema.wire import (
    AnswerAccepted,
    AnswerQuestion,
    AskQuestion,
    GetPending,
    ListSessions,
    Message,
    Observe,
    PendingQuestion,
    Place,
    ReadStream,
    SessionInfo,
    SessionList,
    StartSession,
    StreamEvents,
)

DEPLOY = Path(__file__).resolve().parents[2] / "deploy"
TEACHERS = ("teacher-ada", "teacher-bob")
DENIED_S = 3.0
"""How long a request the ACL drops is waited for: long enough for any reply to arrive."""

NEEDS_OPENSSL = pytest.mark.skipif(
    shutil.which("openssl") is None, reason="needs openssl for the certificates"
)


def _listening(port: int) -> bool:
    with socket.socket() as s:
        return s.connect_ex(("127.0.0.1", port)) == 0


def _configs(tmp: Path, port: int, acl: bool = True) -> dict[str, Path]:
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


def _router(procs: Processes, config: dict[str, Path]) -> None:
    procs.start("router", showme_cmd("router", "--config", str(config["router"])))
    until(lambda: _listening(procs.port), what="the router")


def _dialogd(procs: Processes, config: dict[str, Path], *extra: str) -> None:
    cmd = [sys.executable, "-m", "showme.service.daemon.dialogd", "--db", "memory:"]
    procs.start("dialogd", [*cmd, "--config", str(config["dialogd"]), *extra])


def _robotd(procs: Processes, config: dict[str, Path], cert: str = "robotd") -> None:
    cmd = [sys.executable, "-m", "showme.robotd.cli", "--symbolic"]
    procs.start(f"robotd-{cert}", [*cmd, "--config", str(config[cert])])


def _start(procs: Processes, config: dict[str, Path]) -> None:
    _router(procs, config)
    _dialogd(procs, config)
    _robotd(procs, config)


def _bus(config: dict[str, Path], who: str, identity: str | None = None) -> Bus:
    return Bus.open(zenoh_config(config_file=str(config[who])), Keys(identity=identity or who))


def _session(config: dict[str, Path], teacher: str, learner: str, timeout: float = 60) -> None:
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


def _refused_by_acl(bus: Bus, key: str, message: Message) -> bool:
    """Whether a request gets no reply at all: the router dropped it, nobody saw it."""
    try:
        bus.request(key, message, timeout=DENIED_S)
    except BusError as error:
        return error.reply is None and "nobody answered" in str(error)
    return False


def _refused_with(bus: Bus, command: str, message: Message) -> str:
    """The error code dialogd answers a request on this identity's own key with."""
    with pytest.raises(BusError) as raised:
        bus.request(bus.keys.dialogd(command), message, timeout=10)
    assert raised.value.reply is not None, str(raised.value)
    return raised.value.reply.code


@NEEDS_OPENSSL
def test_acl_refuses_a_teacher_the_robots_camera(procs: Processes, tmp_path: Path) -> None:
    config = _configs(tmp_path, procs.port)
    _start(procs, config)
    teacher = _bus(config, "teacher-ada")
    try:
        assert wait_alive(teacher, teacher.keys.alive("robotd"), 20)
        assert teacher.request(teacher.keys.robot("place"), Place(column=0, piece="Y"))
        # a teacher may not look through the robot's camera
        assert _refused_by_acl(teacher, teacher.keys.robot("observe"), Observe())
    finally:
        teacher.close()


@NEEDS_OPENSSL
@pytest.mark.parametrize("acl", [True, False], ids=["acl", "no-acl"])
def test_a_session_through_the_tls_router(procs: Processes, tmp_path: Path, acl: bool) -> None:
    config = _configs(tmp_path, procs.port, acl=acl)
    _start(procs, config)
    _session(config, "teacher-ada", "t")


@NEEDS_OPENSSL
def test_a_teachers_certificate_cannot_say_robotd_or_another_teacher_is_there(
    procs: Processes, tmp_path: Path
) -> None:
    """A forged presence never reaches dialogd: with robotd's token held by a teacher,
    dialogd sees no robot; with ada's token held by bob, no teacher of ada's."""
    config = _configs(tmp_path, procs.port)
    _router(procs, config)
    _dialogd(procs, config)
    until(lambda: "ready" in (tmp_path / "dialogd.log").read_text(), what="dialogd ready")
    seen: list[tuple[str, bool]] = []
    watcher = _bus(config, "dialogd", "dialogd.showme")  # sees what dialogd's certificate sees
    bob = _bus(config, "teacher-bob")
    ada = _bus(config, "teacher-ada")
    try:
        for key in (watcher.keys.alive("robotd"), watcher.keys.teachers_alive()):  # as dialogd
            watcher.watch_alive(key, lambda key, up: seen.append((key, up)))
        bob.declare_alive(bob.keys.alive("robotd"))
        bob.declare_alive("showme/alive/teacher/teacher-ada/s1/forged")
        bob.declare_alive("showme/alive/dialogd")
        time.sleep(DENIED_S)
        assert seen == []
        assert not watcher.is_alive(watcher.keys.alive("robotd"), timeout=1)
        assert "alive/robotd up" not in (tmp_path / "dialogd.log").read_text()
        # the same keys held by their owners do get through: the test above could fail
        ada.declare_alive("showme/alive/teacher/teacher-ada/s1/real")
        until(lambda: ("showme/alive/teacher/teacher-ada/s1/real", True) in seen, what="ada")
        _robotd(procs, config)
        until(lambda: ("showme/alive/robotd", True) in seen, what="robotd's token")
        until(lambda: "alive/robotd up" in (tmp_path / "dialogd.log").read_text(), what="dialogd")
        assert not any("forged" in key for key, _ in seen)
    finally:
        for bus in (ada, bob, watcher):
            bus.close()


@NEEDS_OPENSSL
def test_a_robotd_with_a_teachers_certificate_is_not_the_robot(
    procs: Processes, tmp_path: Path
) -> None:
    """A robotd process started with ada's certificate serves nothing anyone can reach."""
    config = _configs(tmp_path, procs.port)
    _router(procs, config)
    _robotd(procs, config, cert="teacher-ada")
    until(lambda: "ready" in (tmp_path / "robotd-teacher-ada.log").read_text(), what="robotd")
    watcher = _bus(config, "dialogd", "dialogd.showme")
    try:
        assert not wait_alive(watcher, watcher.keys.alive("robotd"), DENIED_S)
        assert _refused_by_acl(watcher, watcher.keys.robot("observe"), Observe())
    finally:
        watcher.close()


def _first_question(ada: Bus, info: SessionInfo) -> AskQuestion:
    pending = ada.expect(
        ada.keys.dialogd("pending"), GetPending(session_id=info.session_id), PendingQuestion
    )
    assert pending.question is not None
    return pending.question


@NEEDS_OPENSSL
def test_another_teacher_gets_nothing_of_a_session_in_or_out(
    procs: Processes, tmp_path: Path
) -> None:
    """bob answers ada's question, asks for it, reads her learner, subscribes to her keys:
    on her keys the router drops it, on his own dialogd answers `forbidden`, and ada's
    session and learner stay exactly as they were; her own answer then goes through."""
    config = _configs(tmp_path, procs.port)
    _router(procs, config)
    _dialogd(procs, config, "--no-robot")
    ada, bob = _bus(config, "teacher-ada"), _bus(config, "teacher-bob")
    try:
        assert wait_alive(ada, ada.keys.alive("dialogd"), 20)
        ada_heard: list[Message] = []
        bob_heard: list[Message] = []
        ada.subscribe("showme/events/teacher-ada/**", lambda _k, m: ada_heard.append(m))
        bob.subscribe("showme/events/teacher-ada/**", lambda _k, m: bob_heard.append(m))
        bob.subscribe("showme/session/teacher-ada/**", lambda _k, m: bob_heard.append(m))
        bob.subscribe("showme/**", lambda _k, m: bob_heard.append(m))
        start = StartSession(learner="ada-learns", game="tictactoe", seed=3, teacher="sim")
        info = ada.expect(ada.keys.dialogd("start"), start, SessionInfo)
        ask = _first_question(ada, info)
        before = ada.expect(
            ada.keys.dialogd("stream"), ReadStream(learner=info.learner), StreamEvents
        )
        act = SimulatedTeacher(game_spec("tictactoe"), seed=3).answer(ask)
        answer = AnswerQuestion(
            correlation_id=ask.correlation_id, session_id=info.session_id, answer=act
        )

        ada_keys = Keys(identity="teacher-ada")
        for command, message in [
            ("answer", answer),
            ("pending", GetPending(session_id=info.session_id)),
            ("stream", ReadStream(learner=info.learner)),
            ("list", ListSessions()),
        ]:
            assert _refused_by_acl(bob, ada_keys.dialogd(command), message), command
        assert _refused_with(bob, "answer", answer) == "forbidden"
        assert _refused_with(bob, "pending", GetPending(session_id=info.session_id)) == "forbidden"
        assert _refused_with(bob, "stream", ReadStream(learner=info.learner)) == "forbidden"
        assert _refused_with(bob, "start", start.model_copy(update={"session_id": None})) == (
            "forbidden"
        )
        mine = bob.expect(bob.keys.dialogd("list"), ListSessions(), SessionList)
        assert mine.sessions == ()

        after = ada.expect(
            ada.keys.dialogd("stream"), ReadStream(learner=info.learner), StreamEvents
        )
        assert after.events == before.events
        assert _first_question(ada, info) == ask
        heard_before = len(ada_heard)
        accepted = ada.expect(ada.keys.dialogd("answer"), answer, AnswerAccepted)
        assert not accepted.duplicate
        until(lambda: len(ada_heard) > heard_before, what="ada's committed events")
        time.sleep(1.0)  # what reached ada has had time to reach bob too
        assert bob_heard == []
    finally:
        ada.close()
        bob.close()


@NEEDS_OPENSSL
def test_a_client_without_a_certificate_of_this_ca_is_refused(
    procs: Processes, tmp_path: Path
) -> None:
    config = _configs(tmp_path, procs.port)
    _router(procs, config)
    _dialogd(procs, config)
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
    ada = _bus(config, "teacher-ada")  # the same config with ada's own certificate gets in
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
    config = _configs(tmp_path, procs.port)
    _router(procs, config)
    _dialogd(procs, config, "--no-robot")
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
@pytest.mark.xfail(
    strict=True,
    reason="dialogd takes any teacher token naming a session as that session's teacher: "
    "Dialogd._teacher_changed drops the identity chunk that session_of_teacher returns, so "
    "bob's token under his own keys resumes ada's session (engine bug, reported)",
)
def test_another_teachers_token_does_not_bring_back_a_session(
    procs: Processes, tmp_path: Path
) -> None:
    """ada's teacher goes away, her session pauses (teacher_gone); bob then holds a token
    on his own keys naming her session: her session must stay paused."""
    config = _configs(tmp_path, procs.port)
    _router(procs, config)
    _dialogd(procs, config, "--no-robot", "--teacher-grace", "1")
    ada, bob = _bus(config, "teacher-ada"), _bus(config, "teacher-bob")
    try:
        assert wait_alive(ada, ada.keys.alive("dialogd"), 20)
        start = StartSession(learner="ada-away", game="tictactoe", seed=1)
        info = ada.expect(ada.keys.dialogd("start"), start, SessionInfo)
        present = _bus(config, "teacher-ada")
        present.declare_alive(present.keys.teacher_alive(info.session_id, present.zid))
        time.sleep(1.0)
        present.close()  # ada's teacher goes away

        def status() -> str:
            pending = ada.expect(
                ada.keys.dialogd("pending"), GetPending(session_id=info.session_id), PendingQuestion
            )
            return pending.session.status

        until(lambda: status() == "paused", what="ada's session to pause")
        bob.declare_alive(bob.keys.teacher_alive(info.session_id, bob.zid))
        time.sleep(DENIED_S)
        assert status() == "paused"
    finally:
        ada.close()
        bob.close()

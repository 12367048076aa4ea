"""Identities under the TLS router: what one teacher's certificate may not do is tried for
real and must change nothing (forged presence, another teacher's session in or out), and
each refusal has a twin that goes through, so the test can fail."""

from __future__ import annotations

import time
from pathlib import Path

from conftest import Processes, until
from deployment import (
    DENIED_S,
    NEEDS_OPENSSL,
    bus_as,
    deployment_configs,
    refused_by_acl,
    refused_with,
    start_dialogd,
    start_robotd,
    start_router,
)

from showme.bus import Bus, wait_alive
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
    ReadStream,
    SessionInfo,
    SessionList,
    StartSession,
    StreamEvents,
)


@NEEDS_OPENSSL
def test_a_teachers_certificate_cannot_say_robotd_or_another_teacher_is_there(
    procs: Processes, tmp_path: Path
) -> None:
    """A forged presence never reaches dialogd: with robotd's token held by a teacher,
    dialogd sees no robot; with ada's token held by bob, no teacher of ada's."""
    config = deployment_configs(tmp_path, procs.port)
    start_router(procs, config)
    start_dialogd(procs, config)
    until(lambda: "ready" in (tmp_path / "dialogd.log").read_text(), what="dialogd ready")
    seen: list[tuple[str, bool]] = []
    watcher = bus_as(config, "dialogd", "dialogd.showme")  # sees what dialogd's certificate sees
    bob = bus_as(config, "teacher-bob")
    ada = bus_as(config, "teacher-ada")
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
        start_robotd(procs, config)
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
    config = deployment_configs(tmp_path, procs.port)
    start_router(procs, config)
    start_robotd(procs, config, cert="teacher-ada")
    until(lambda: "ready" in (tmp_path / "robotd-teacher-ada.log").read_text(), what="robotd")
    watcher = bus_as(config, "dialogd", "dialogd.showme")
    try:
        assert not wait_alive(watcher, watcher.keys.alive("robotd"), DENIED_S)
        assert refused_by_acl(watcher, watcher.keys.robot("observe"), Observe())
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
    config = deployment_configs(tmp_path, procs.port)
    start_router(procs, config)
    start_dialogd(procs, config, "--no-robot")
    ada, bob = bus_as(config, "teacher-ada"), bus_as(config, "teacher-bob")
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
            assert refused_by_acl(bob, ada_keys.dialogd(command), message), command
        assert refused_with(bob, "answer", answer) == "forbidden"
        assert refused_with(bob, "pending", GetPending(session_id=info.session_id)) == "forbidden"
        assert refused_with(bob, "stream", ReadStream(learner=info.learner)) == "forbidden"
        assert refused_with(bob, "start", start.model_copy(update={"session_id": None})) == (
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
def test_another_teachers_token_does_not_bring_back_a_session(
    procs: Processes, tmp_path: Path
) -> None:
    """ada's teacher goes away, her session pauses (teacher_gone); bob then holds a token
    on his own keys naming her session: her session must stay paused."""
    config = deployment_configs(tmp_path, procs.port)
    start_router(procs, config)
    start_dialogd(procs, config, "--no-robot", "--teacher-grace", "1")
    ada, bob = bus_as(config, "teacher-ada"), bus_as(config, "teacher-bob")
    try:
        assert wait_alive(ada, ada.keys.alive("dialogd"), 20)
        start = StartSession(learner="ada-away", game="tictactoe", seed=1)
        info = ada.expect(ada.keys.dialogd("start"), start, SessionInfo)
        present = bus_as(config, "teacher-ada")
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

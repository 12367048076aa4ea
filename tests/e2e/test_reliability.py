"""Processes dying mid-session: the others notice, the session pauses, and goes on."""

from __future__ import annotations

import queue
import signal
from pathlib import Path

from conftest import Processes, export_and_replay, until

from showme.bus import Bus, wait_alive
from showme.clients.simulated.teacher import SimulatedTeacher
from showme.clients.teachers.link import TeacherLink
from showme.schema.game import CONNECT4, game_spec
from showme.schema.wire import (
    AnswerAccepted,
    AnswerQuestion,
    AskQuestion,
    GetPending,
    Message,
    PendingQuestion,
    ReadStream,
    SessionInfo,
    SessionStatus,
    StartSession,
    StreamEvents,
)


def _pending(bus: Bus, session_id: str) -> PendingQuestion:
    return bus.expect(
        bus.keys.dialogd("pending"), GetPending(session_id=session_id), PendingQuestion
    )


def _answer(bus: Bus, oracle: SimulatedTeacher, ask: AskQuestion) -> None:
    act = oracle.answer(ask)
    assert act is not None
    bus.expect(
        bus.keys.dialogd("answer"),
        AnswerQuestion(correlation_id=ask.correlation_id, session_id=ask.session_id, answer=act),
        AnswerAccepted,
    )


def _finish(bus: Bus, info: SessionInfo) -> str:
    link = TeacherLink(bus, SimulatedTeacher(game_spec(info.game), seed=0, noise=0.0), info)
    link.attach()
    return link.run().status


def test_robotd_killed_pauses_the_session_and_it_goes_on_when_back(
    procs: Processes, client: Bus
) -> None:
    procs.dialogd()
    robotd = procs.robotd()
    assert wait_alive(client, client.keys.alive("robotd"), 20)
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    info = client.expect(
        client.keys.dialogd("start"), StartSession(learner="R", policy="best"), SessionInfo
    )
    statuses: queue.Queue[Message] = queue.Queue()
    client.subscribe(client.keys.status(info.session_id), lambda _k, m: statuses.put(m))
    oracle = SimulatedTeacher(CONNECT4, seed=0, noise=0.0)
    _answer(client, oracle, until(lambda: _pending(client, info.session_id).question))
    asked = until(lambda: _pending(client, info.session_id).question)
    procs.stop(robotd, signal.SIGKILL)
    paused = statuses.get(timeout=20)
    assert isinstance(paused, SessionStatus) and paused.status == "paused"
    assert "robot" in paused.reason
    assert _pending(client, info.session_id).question is None
    procs.robotd()
    running = statuses.get(timeout=20)
    assert isinstance(running, SessionStatus) and running.status == "running"
    again = until(lambda: _pending(client, info.session_id).question)
    assert again.correlation_id == asked.correlation_id
    assert _finish(client, info) == "finished"


def test_dialogd_killed_then_restarted_resumes_from_the_store(
    procs: Processes, client: Bus, tmp_path: Path
) -> None:
    db = f"sqlite:///{tmp_path / 'events.db'}"
    dialogd = procs.dialogd("--no-robot", "--db", db)
    alive: queue.Queue[bool] = queue.Queue()
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    client.watch_alive(client.keys.alive("dialogd"), lambda _k, up: alive.put(up))
    assert alive.get(timeout=10) is True
    info = client.expect(
        client.keys.dialogd("start"), StartSession(learner="D", policy="best", seed=3), SessionInfo
    )
    oracle = SimulatedTeacher(CONNECT4, seed=3, noise=0.0)
    for _ in range(3):
        _answer(client, oracle, until(lambda: _pending(client, info.session_id).question))
    asked = until(lambda: _pending(client, info.session_id).question)
    committed = client.expect(
        client.keys.dialogd("stream"), ReadStream(learner="D"), StreamEvents
    ).events
    procs.stop(dialogd, signal.SIGKILL)
    assert alive.get(timeout=20) is False  # the client noticed
    procs.dialogd("--no-robot", "--db", db)
    assert alive.get(timeout=20) is True
    again = until(lambda: _pending(client, info.session_id).question)
    assert (again.correlation_id, again.question) == (asked.correlation_id, asked.question)
    after = client.expect(
        client.keys.dialogd("stream"), ReadStream(learner="D"), StreamEvents
    ).events
    assert after[: len(committed)] == committed  # nothing committed was lost
    assert [e.type for e in after[len(committed) :]] == ["SessionResumed"]  # the take-over, said
    assert _finish(client, info) == "finished"
    export_and_replay(db, "D", tmp_path)  # a log cut by SIGKILL replays whole


def test_no_robot_yet_says_so_and_waits_for_it(procs: Processes, client: Bus) -> None:
    procs.dialogd()
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    info = client.expect(client.keys.dialogd("start"), StartSession(learner="W"), SessionInfo)
    waiting = until(lambda: _pending(client, info.session_id).session.reason)
    assert "no robot present" in waiting and "--no-robot" in waiting
    procs.robotd()
    assert until(lambda: _pending(client, info.session_id).question).turn == 0

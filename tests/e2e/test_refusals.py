"""Every kind of bad command a live dialogd may meet, sent again over Zenoh on loopback: each
gets a one-line refusal with its own code, nothing is written, dialogd stays up, and the
database still loads after a restart (and replays)."""

from __future__ import annotations

import json
import signal
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from conftest import Processes, export_and_replay, until

from showme.bus import Bus, wait_alive, zenoh_config
from showme.schema.acts import Affirm, Demonstration, Inform, TeacherStart
from showme.schema.board import Board
from showme.schema.game import TICTACTOE
from showme.schema.keys import Keys
from showme.schema.wire import (
    AnswerQuestion,
    ErrorReply,
    GetPending,
    ListSessions,
    PauseSession,
    PendingQuestion,
    ReadStream,
    SessionInfo,
    SessionList,
    decode,
)
from showme.service.sessions.checks import CONTROL
from showme.service.store import open_store


def _send(
    bus: Bus, command: str, payload: dict[str, Any] | bytes, until_served: float = 0.0
) -> Any:
    """dialogd's reply; with `until_served`, asked again for that many seconds while nothing
    serves the key: a restarted dialogd's queryable may reach this peer a moment after its
    liveliness token, and a query nothing serves reaches no dialogd (so asking again cannot
    start a second session)."""
    data = payload if isinstance(payload, bytes) else json.dumps(payload).encode()
    deadline = time.monotonic() + until_served
    while True:
        replies = list(bus.session.get(bus.keys.dialogd(command), payload=data, timeout=20))
        if replies or time.monotonic() >= deadline:
            break
        time.sleep(0.2)
    assert replies, f"dialogd did not answer {command}"
    return decode(bytes(replies[0].ok.payload.to_bytes()))


def _refused(bus: Bus, command: str, payload: dict[str, Any] | bytes, code: str) -> str:
    reply = _send(bus, command, payload)
    assert isinstance(reply, ErrorReply), (payload, reply)
    assert reply.code == code, (payload, reply)
    assert "\n" not in reply.message and reply.message
    return reply.message


def _pending(bus: Bus, session_id: str) -> PendingQuestion:
    reply = _send(bus, "pending", GetPending(session_id=session_id).model_dump())
    assert isinstance(reply, PendingQuestion), reply
    return reply


@pytest.fixture
def db(tmp_path: Path) -> str:
    return f"sqlite:///{tmp_path / 'events.db'}"


@pytest.fixture
def bob(procs: Processes) -> Iterator[Bus]:
    # A peer: it is opened before dialogd listens, and a client would fail at open.
    bus = Bus.open(zenoh_config(connect=[procs.endpoint], mode="peer"), Keys(identity="bob"))
    yield bus
    bus.close()


def _start(name: str, **fields: Any) -> dict[str, Any]:
    return {"type": "StartSession", "learner": name, **fields}


def test_bad_starts_are_refused_before_anything_is_written(
    procs: Processes, client: Bus, db: str, tmp_path: Path
) -> None:
    dialogd = procs.dialogd("--no-robot", "--db", db)
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    cases = [
        (_start("g1", game="chess"), "unknown_game"),
        (_start("g1", policy="greedy"), "unknown_policy"),
        (_start("g1", session_id="q/r"), "bad_name"),
        *[(_start(name), "bad_name") for name in ("a/b", "", "x*", "$x", "a" * 65, "é")],
        (_start("g1", params={"max_turns": "abc"}), "bad_params"),
        (_start("g1", params={"max_turns": 0}), "bad_params"),
        (_start("g1", params={"p_u": 5}), "bad_params"),
        (_start("g1", params={"p_u": -1}), "bad_params"),
        (_start("g1", params={"colour": "red"}), "bad_params"),
        (_start("g1", params={"blob": "x" * 5000}), "too_large"),
    ]
    for payload, code in cases:
        _refused(client, "start", payload, code)
    message = _refused(client, "start", _start("g1", params={"p_u": 5}), "bad_params")
    assert "p_u" in message and "less than or equal to 1" in message  # the whole reason
    huge = json.dumps(_start("g1", params={"x": "y" * (10 * 1024 * 1024)})).encode()
    _refused(client, "start", huge, "too_large")
    _refused(client, "start", json.dumps(_start("n" * 1024 * 1024)).encode(), "too_large")
    store = open_store(db)
    assert store.read_all() == [] and store.sessions() == []
    store.close()
    procs.stop(dialogd, signal.SIGKILL)
    procs.dialogd("--no-robot", "--db", db)  # it starts on the database it wrote
    assert until(lambda: wait_alive(client, client.keys.alive("dialogd"), 5) or None)
    info = decode_info(_send(client, "start", _start("g1", game="tictactoe"), until_served=20))
    assert info.status == "running"


def test_no_text_that_could_hurt_a_terminal_is_taken(
    procs: Processes, client: Bus, db: str
) -> None:
    """Control characters in any text, ids that break the name rule on every command,
    seeds, p_u and wire versions out of range: each refused, nothing written or echoed."""
    procs.dialogd("--no-robot", "--db", db)
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    info = decode_info(_send(client, "start", _start("t1", game="tictactoe")))
    cases: list[tuple[str, dict[str, Any], str]] = [
        (
            "pause",
            {"type": "PauseSession", "session_id": info.session_id, "reason": "\x1b[2Jgone"},
            "bad_text",
        ),
        (
            "pause",
            {"type": "PauseSession", "session_id": info.session_id, "reason": "a\u202eb"},
            "bad_text",
        ),
        ("start", _start("t2", teacher="sim\r\n"), "bad_text"),
        ("start", _start("t2", game="tic\x07tactoe"), "bad_text"),
        (
            "game-start",
            {"type": "StartGame", "learner": "t1", "opponent": "\x1b]0;x\x07"},
            "bad_text",
        ),
        ("pause", {"type": "PauseSession", "session_id": "x\nINJECTED"}, "bad_name"),
        ("pending", {"type": "GetPending", "session_id": "x\n"}, "bad_name"),
        ("list", {"type": "ListSessions", "learner": "a/b"}, "bad_name"),
        ("stream", {"type": "ReadStream", "learner": "*"}, "bad_name"),
        ("resume", {"type": "ResumeSession", "learner": "x y"}, "bad_name"),
        (
            "answer",
            {
                "type": "AnswerQuestion",
                "session_id": info.session_id,
                "correlation_id": "c\n",
                "answer": {"type": "TeacherStart"},
            },
            "bad_name",
        ),
        ("start", _start("t2", params={"p_u": 5e-324}), "bad_params"),
        ("start", _start("t2", seed=10**30), "malformed"),
        ("game-start", {"type": "StartGame", "learner": "t1", "seed": -(10**30)}, "malformed"),
        ("list", {"type": "ListSessions", "schema_version": -1}, "malformed"),
        ("list", {"type": "ListSessions", "schema_version": 2}, "malformed"),
    ]
    for command, payload, code in cases:
        message = _refused(client, command, payload, code)
        assert not CONTROL.search(message), (payload, message)
    listed = _send(client, "list", ListSessions(learner="t1").model_dump())
    assert isinstance(listed, SessionList) and [s.status for s in listed.sessions] == ["running"]


def decode_info(reply: Any) -> SessionInfo:
    assert isinstance(reply, SessionInfo), reply
    return reply


def test_wrong_acts_and_impossible_demonstrations_are_refused(
    procs: Processes, client: Bus, db: str
) -> None:
    procs.dialogd("--no-robot", "--db", db)
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    info = decode_info(_send(client, "start", _start("w1", game="tictactoe")))
    ask = until(lambda: _pending(client, info.session_id).question)
    yes = AnswerQuestion(
        correlation_id=ask.correlation_id, session_id=info.session_id, answer=Affirm()
    )
    message = _refused(client, "answer", yes.model_dump(mode="json"), "wrong_act")
    assert "Start" in message
    start = yes.model_copy(update={"answer": TeacherStart()})
    assert _send(client, "answer", start.model_dump(mode="json")).type == "AnswerAccepted"
    ask = until(lambda: _pending(client, info.session_id).question)
    assert ask.question.act.type == "RequestNewWinCondition"
    board = Board.from_pieces(TICTACTOE, [(0, "X"), (1, "X"), (2, "X")])
    wrong_player = Inform(demonstration=Demonstration(board=board, pattern=(0, 1, 2), player=99))
    bad = AnswerQuestion(
        correlation_id=ask.correlation_id, session_id=info.session_id, answer=wrong_player
    )
    message = _refused(client, "answer", bad.model_dump(mode="json"), "bad_answer")
    assert "no player 99" in message
    assert _pending(client, info.session_id).question == ask  # still the same question


def test_session_ids_are_unique_in_the_store_across_restarts(
    procs: Processes, client: Bus, db: str, tmp_path: Path
) -> None:
    dialogd = procs.dialogd("--no-robot", "--db", db)
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    decode_info(_send(client, "start", _start("reuse1", game="tictactoe", session_id="same")))
    procs.stop(dialogd, signal.SIGTERM)
    procs.dialogd("--no-robot", "--db", db)
    assert until(lambda: wait_alive(client, client.keys.alive("dialogd"), 5) or None)
    payload = _start("reuse2", game="tictactoe", session_id="same")
    _refused(client, "start", payload, "session_exists")
    log = export_and_replay(db, "reuse1", tmp_path)
    assert all(json.loads(line)["stream_id"] == "reuse1" for line in log.read_text().splitlines())


def test_a_new_session_ends_the_learners_previous_one_durably(
    procs: Processes, client: Bus, db: str, tmp_path: Path
) -> None:
    procs.dialogd("--no-robot", "--db", db)
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    started = [
        decode_info(_send(client, "start", _start("many", game="tictactoe"))) for _ in range(30)
    ]
    listed = _send(client, "list", ListSessions(learner="many").model_dump())
    assert isinstance(listed, SessionList)
    running = [s for s in listed.sessions if s.status != "finished"]
    assert [s.session_id for s in running] == [started[-1].session_id]
    old = PauseSession(session_id=started[0].session_id).model_dump()
    reply = _send(client, "pause", old)
    assert not (isinstance(reply, ErrorReply) and reply.code == "internal"), reply
    store = open_store(db)
    assert [r.session_id for r in store.sessions(learner="many") if r.status != "finished"] == [
        started[-1].session_id
    ]
    store.close()
    export_and_replay(db, "many", tmp_path)


def test_another_identity_can_neither_answer_pause_nor_read(
    procs: Processes, client: Bus, bob: Bus, db: str
) -> None:
    procs.dialogd("--no-robot", "--db", db)
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    info = decode_info(_send(client, "start", _start("ada-l", game="tictactoe")))
    ask = until(lambda: _pending(client, info.session_id).question)
    answer = AnswerQuestion(
        correlation_id=ask.correlation_id, session_id=info.session_id, answer=TeacherStart()
    )
    assert wait_alive(bob, bob.keys.alive("dialogd"), 20)
    _refused(bob, "answer", answer.model_dump(mode="json"), "forbidden")
    _refused(bob, "pause", PauseSession(session_id=info.session_id).model_dump(), "forbidden")
    _refused(bob, "pending", GetPending(session_id=info.session_id).model_dump(), "forbidden")
    _refused(bob, "stream", ReadStream(learner="ada-l").model_dump(), "forbidden")
    _refused(bob, "start", _start("ada-l", game="tictactoe"), "forbidden")
    listed = _send(bob, "list", ListSessions().model_dump())
    assert isinstance(listed, SessionList) and listed.sessions == ()
    assert _pending(client, info.session_id).question == ask  # nothing changed for ada


def test_a_session_pauses_when_its_teacher_goes_and_goes_on_when_back(
    procs: Processes, client: Bus, db: str
) -> None:
    procs.dialogd("--no-robot", "--db", db, "--teacher-grace", "1")
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    info = decode_info(_send(client, "start", _start("gone", game="tictactoe")))
    teacher = Bus.open(zenoh_config(connect=[procs.endpoint]))
    teacher.declare_alive(teacher.keys.teacher_alive(info.session_id, teacher.zid))
    time.sleep(1.0)
    teacher.close()  # the teacher's client vanished
    paused = until(
        lambda: ((p := _pending(client, info.session_id)).session.status == "paused" and p) or None
    )
    assert "teacher went away" in (paused.session.reason or "")
    back = Bus.open(zenoh_config(connect=[procs.endpoint]))
    back.declare_alive(back.keys.teacher_alive(info.session_id, back.zid))
    assert until(lambda: _pending(client, info.session_id).question)
    back.close()
    store = open_store(db)
    causes = [r.event for r in store.read("gone") if r.event.type == "SessionPaused"]
    assert [e.cause for e in causes] == ["teacher_gone"]  # type: ignore[union-attr]
    store.close()

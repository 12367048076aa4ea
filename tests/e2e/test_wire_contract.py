"""A repeated answer is applied once; a malformed payload gets an error and changes nothing."""

from __future__ import annotations

import json
import subprocess

from conftest import Processes, until

from showme.bus import Bus, wait_alive
from showme.clients.presentation.session_report import describe
from showme.clients.simulated.sessions import PAPER_DEMONSTRATIONS, run_session
from showme.schema.acts import TeacherStart
from showme.schema.wire import (
    AnswerAccepted,
    AnswerQuestion,
    ErrorReply,
    GetPending,
    PendingQuestion,
    ReadStream,
    SessionInfo,
    StartSession,
    StreamEvents,
    decode,
)
from showme.stack import showme_cmd


def _events(bus: Bus, learner: str) -> tuple[object, ...]:
    return bus.expect(bus.keys.dialogd("stream"), ReadStream(learner=learner), StreamEvents).events


def _raw(bus: Bus, key: str, payload: bytes) -> object:
    replies = list(bus.session.get(key, payload=payload, timeout=10))
    return decode(bytes(replies[0].ok.payload.to_bytes()))


def test_repeated_answer_is_applied_once(procs: Processes, client: Bus) -> None:
    procs.dialogd("--no-robot")
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    info = client.expect(client.keys.dialogd("start"), StartSession(learner="L"), SessionInfo)
    pending = until(
        lambda: (
            client.expect(
                client.keys.dialogd("pending"),
                GetPending(session_id=info.session_id),
                PendingQuestion,
            ).question
        ),
        what="the first question",
    )
    answer = AnswerQuestion(
        correlation_id=pending.correlation_id, session_id=info.session_id, answer=TeacherStart()
    )
    first = client.expect(client.keys.dialogd("answer"), answer, AnswerAccepted)
    after_first = _events(client, "L")
    again = client.expect(client.keys.dialogd("answer"), answer, AnswerAccepted)
    assert (first.duplicate, again.duplicate) == (False, True)
    assert _events(client, "L") == after_first


def test_malformed_payloads_get_an_error_and_change_nothing(procs: Processes, client: Bus) -> None:
    procs.dialogd("--no-robot")
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    client.expect(client.keys.dialogd("start"), StartSession(learner="M"), SessionInfo)
    before = _events(client, "M")
    for payload in (
        b"not json",
        b'{"type": "Nope"}',
        b'{"type": "AnswerQuestion"}',
        json.dumps({"type": "StartSession", "learner": "M", "schema_version": 99}).encode(),
    ):
        reply = _raw(client, client.keys.dialogd("answer"), payload)
        assert isinstance(reply, ErrorReply) and reply.code == "malformed", payload
    unknown = AnswerQuestion(correlation_id="nobody.3", session_id="nobody", answer=TeacherStart())
    reply = _raw(client, client.keys.dialogd("answer"), unknown.model_dump_json().encode())
    assert isinstance(reply, ErrorReply) and reply.code == "unknown_session"
    assert _events(client, "M") == before


def test_demo_through_the_stack_prints_the_in_process_output() -> None:
    """With the robot library installed, robotd places the demonstrations in the
    simulation and dialogd reads them back through the camera; symbolic otherwise."""
    out = subprocess.run(
        showme_cmd("demo", "--json"), capture_output=True, check=True, timeout=60
    ).stdout
    expected = describe(run_session("connect4", "scripted", 0, script=PAPER_DEMONSTRATIONS))
    assert json.loads(out) == json.loads(json.dumps(expected))


def test_each_committed_event_is_published_per_learner_and_session(
    procs: Processes, client: Bus
) -> None:
    procs.dialogd("--no-robot")
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    heard: list[tuple[str, int]] = []
    client.subscribe(
        client.keys.events_of("P"),
        lambda key, m: heard.append((key, getattr(m, "stream_version", -1))),
    )
    info = client.expect(client.keys.dialogd("start"), StartSession(learner="P"), SessionInfo)
    ask = until(
        lambda: (
            client.expect(
                client.keys.dialogd("pending"),
                GetPending(session_id=info.session_id),
                PendingQuestion,
            ).question
        )
    )
    client.expect(
        client.keys.dialogd("answer"),
        AnswerQuestion(
            correlation_id=ask.correlation_id, session_id=info.session_id, answer=TeacherStart()
        ),
        AnswerAccepted,
    )
    stored = _events(client, "P")
    until(lambda: len(heard) == len(stored), what="every event published")
    assert heard == [
        (client.keys.events("P", info.session_id), v) for v in range(1, len(stored) + 1)
    ]

"""Property-based fuzzing of dialogd's wire (hypothesis) against one live dialogd.

Random bytes, random JSON, messages of the right shape with wrong values, huge strings,
bad names, acts that do not fit the question, unknown and real sessions, under several
identities, sent to dialogd's command keys. Each must get exactly one reply that is a
showme message, never an `internal` error; afterwards dialogd is alive and answering, its
resident memory stayed within `RSS_GROWTH_MIB` of what it was before, every stream in the
store has contiguous versions, every learner exports and replays exactly, and a new
dialogd starts on that database and lists the same sessions.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from conftest import Processes, export_and_replay, until
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from showme.bus import Bus, wait_alive
from showme.schema.acts import TeacherStart
from showme.schema.keys import SESSION_COMMANDS, Keys, name_problem
from showme.schema.wire import (
    AnswerAccepted,
    AnswerQuestion,
    ErrorReply,
    GetPending,
    ListSessions,
    PendingQuestion,
    SessionInfo,
    SessionList,
    StartSession,
    decode,
    encode,
)
from showme.service.store import open_store

EXAMPLES = 300
RSS_GROWTH_MIB = 64
IDENTITIES = ("local", "mallory", "teacher-ada")
GOOD_NAMES = ("fz-a", "fz.b", "Fz_c")
HUGE = 400_000  # past dialogd's 256 KiB limit


def rss_kib(pid: int) -> int:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1])
    raise AssertionError(f"no VmRSS for {pid}")


json_values = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(-(2**70), 2**70)
    | st.floats(allow_nan=False)
    | st.text(max_size=20),
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4)
    ),
    max_leaves=12,
)
bad_names = st.one_of(
    st.sampled_from(["", "a/b", "*", "**", "$*", "-a", ".x", "a b", "é", "a#b", "a?b"]),
    st.text(min_size=1, max_size=12).filter(lambda s: name_problem(s) is not None),
    st.integers(65, 2000).map(lambda n: "n" * n),
)
names = st.one_of(st.sampled_from(GOOD_NAMES), bad_names)
numbers = st.one_of(
    st.integers(-5, 300), st.integers(-(2**70), 2**70), st.floats(), st.text(max_size=3)
)
params = st.one_of(
    st.just({}),
    st.fixed_dictionaries({}, optional={"p_u": numbers, "max_turns": numbers, "noise": numbers}),
    st.dictionaries(st.text(max_size=6), json_values, max_size=3),
    st.integers(4000, 20000).map(lambda n: {"blob": "b" * n}),
)
boards = st.fixed_dictionaries(
    {
        "rows": st.integers(-1, 40),
        "cols": st.integers(-1, 40),
        "cells": st.lists(
            st.lists(st.sampled_from(["X", "O", "Y", "R", "B3", "TDRF", ""])), max_size=50
        ),
    }
)
acts = st.one_of(
    st.sampled_from(
        [{"type": t} for t in ("Affirm", "Negate", "TeacherStart", "TeacherFinish", "Inform")]
    ),
    st.fixed_dictionaries(
        {"type": st.just("Inform"), "value": st.none() | st.booleans()},
        optional={
            "demonstration": st.fixed_dictionaries(
                {"board": boards, "pattern": st.lists(st.integers(-3, 60), max_size=6)},
                optional={"player": st.integers(-1, 3)},
            )
        },
    ),
    json_values,
)


def messages(real_sessions: list[str], real_questions: list[str]) -> st.SearchStrategy[Any]:
    """Dicts of every command's shape, each field good or bad, sometimes with extras."""
    sessions = st.one_of(names, st.sampled_from(real_sessions))
    correlations = st.one_of(
        st.text(max_size=30),
        st.sampled_from(real_questions),
        st.builds(lambda s, n: f"{s}.{n}", st.sampled_from(real_sessions), st.integers(-2, 50)),
    )
    shapes = [
        st.fixed_dictionaries(
            {
                "type": st.just("StartSession"),
                "learner": names,
                "game": st.sampled_from(
                    ["connect4", "tictactoe", "quarto", "gobblet", "chess", ""]
                ),
                "policy": st.sampled_from(["best", "semi-random", "visual", "scripted", "nope"]),
            },
            optional={
                "seed": numbers,
                "params": params,
                "teacher": st.text(max_size=80),
                "session_id": st.none() | names,
            },
        ),
        st.fixed_dictionaries(
            {"type": st.just("ResumeSession")},
            optional={"session_id": st.none() | sessions, "learner": st.none() | names},
        ),
        st.fixed_dictionaries(
            {"type": st.just("ListSessions")}, optional={"learner": st.none() | names}
        ),
        st.fixed_dictionaries(
            {"type": st.just("PauseSession"), "session_id": sessions},
            optional={"reason": st.one_of(st.text(), st.integers(300, 5000).map("r".__mul__))},
        ),
        st.fixed_dictionaries({"type": st.just("GetPending"), "session_id": sessions}),
        st.fixed_dictionaries({"type": st.just("ReadStream"), "learner": names}),
        st.fixed_dictionaries(
            {
                "type": st.just("AnswerQuestion"),
                "correlation_id": correlations,
                "session_id": sessions,
                "answer": acts,
            }
        ),
        st.fixed_dictionaries(
            {"type": st.sampled_from(["Observe", "Reset", "SessionInfo", "ErrorReply", "Nope", ""])}
        ),
    ]
    extras = st.fixed_dictionaries({}, optional={"schema_version": numbers, "zzz": json_values})
    sometimes = st.integers(0, 3).flatmap(lambda i: extras if i == 0 else st.just({}))
    return st.builds(lambda m, e: {**m, **e}, st.one_of(shapes), sometimes)


def payloads(real_sessions: list[str], real_questions: list[str]) -> st.SearchStrategy[bytes]:
    shaped = messages(real_sessions, real_questions).map(lambda m: json.dumps(m).encode())
    others = st.one_of(
        json_values.map(lambda v: json.dumps(v).encode()),
        st.binary(max_size=200),
        st.integers(0, HUGE).map(
            lambda n: json.dumps({"type": "StartSession", "learner": "x" * n}).encode()
        ),
        st.integers(0, HUGE).map(lambda n: b"{" * n),
    )
    # two in three shaped like a command, so that many get past parsing to the engine's checks
    return st.integers(0, 2).flatmap(lambda i: others if i == 0 else shaped)


def ask(bus: Bus, key: str, payload: bytes) -> list[Any]:
    """Every reply to one raw query, decoded."""
    replies = []
    for reply in bus.session.get(key, payload=payload, timeout=20):
        assert reply.ok is not None, f"{key}: an error reply from zenoh: {reply.err}"
        replies.append(decode(bytes(reply.ok.payload.to_bytes())))
    return replies


def test_dialogd_survives_random_wire_messages(
    procs: Processes, client: Bus, tmp_path: Path
) -> None:
    db = str(tmp_path / "events.db")
    proc = procs.dialogd("--no-robot", "--db", db)
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    start = StartSession(learner="fz-real", game="tictactoe", seed=1)
    info = client.expect(client.keys.dialogd("start"), start, SessionInfo)
    pending = client.expect(
        client.keys.dialogd("pending"), GetPending(session_id=info.session_id), PendingQuestion
    )
    assert pending.question is not None
    real_sessions, real_questions = [info.session_id], [pending.question.correlation_id]
    rss_before = rss_kib(proc.pid)
    sent: list[bytes] = []
    codes: dict[str, int] = {}

    def send(key: str, payload: bytes) -> None:
        replies = ask(client, key, payload)
        sent.append(payload)
        assert len(replies) == 1, (key, payload[:200], replies)
        reply = replies[0]
        code = reply.code if isinstance(reply, ErrorReply) else reply.type
        codes[code] = codes.get(code, 0) + 1
        if isinstance(reply, ErrorReply):
            assert reply.code != "internal", (key, payload[:300], reply.message)
            assert "\n" not in reply.message

    for command in SESSION_COMMANDS:  # the edges, on every command key
        for edge in (b"", b"null", b"{}", b"[]", b'"x"', b"\xff\xfe", b"x" * HUGE, encode(start)):
            send(Keys().dialogd(command), edge)

    @settings(
        max_examples=EXAMPLES,
        deadline=None,
        derandomize=True,
        suppress_health_check=list(HealthCheck),
        database=None,
    )
    @given(
        command=st.sampled_from(SESSION_COMMANDS),
        identity=st.sampled_from(IDENTITIES),
        payload=payloads(real_sessions, real_questions),
    )
    def fuzz(command: str, identity: str, payload: bytes) -> None:
        send(Keys(identity=identity).dialogd(command), payload)

    fuzz()
    print(f"fuzz: {len(sent)} payloads, replies by kind {sorted(codes.items())}")
    assert proc.poll() is None

    # still answering, and a real turn still goes through
    again = client.expect(
        client.keys.dialogd("start"), start.model_copy(update={"learner": "after"}), SessionInfo
    )
    first = client.expect(
        client.keys.dialogd("pending"), GetPending(session_id=again.session_id), PendingQuestion
    ).question
    assert first is not None
    answer = AnswerQuestion(
        correlation_id=first.correlation_id, session_id=again.session_id, answer=TeacherStart()
    )
    client.expect(client.keys.dialogd("answer"), answer, AnswerAccepted)
    growth_mib = (rss_kib(proc.pid) - rss_before) / 1024
    print(f"fuzz: dialogd RSS grew {growth_mib:.1f} MiB (from {rss_before / 1024:.1f} MiB)")
    assert growth_mib < RSS_GROWTH_MIB

    # the store is consistent: contiguous versions, every learner replays exactly
    store = open_store(db if "://" in db else f"sqlite:///{db}")
    try:
        versions: dict[str, list[int]] = {}
        for recorded in store.read_all():
            versions.setdefault(recorded.stream_id, []).append(recorded.stream_version)
    finally:
        store.close()
    for stream, seen in versions.items():
        assert sorted(seen) == list(range(1, len(seen) + 1)), stream
    assert {"fz-real", "after"} <= set(versions)
    for learner in versions:
        export_and_replay(db, learner, tmp_path)

    # a new dialogd on the same database lists the same sessions
    listed = client.expect(client.keys.dialogd("list"), ListSessions(), SessionList)
    proc.terminate()
    assert proc.wait(timeout=20) == 0
    until(lambda: not client.is_alive(client.keys.alive("dialogd"), timeout=0.5), what="gone")
    procs.dialogd("--no-robot", "--db", db)
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    relisted = client.expect(client.keys.dialogd("list"), ListSessions(), SessionList)
    assert {s.session_id for s in relisted.sessions} == {s.session_id for s in listed.sessions}
    assert "Traceback" not in (tmp_path / "dialogd.log").read_text()

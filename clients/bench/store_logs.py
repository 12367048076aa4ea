"""The long logs of `showme bench store`: building them, and resuming and reading them back.

A log is built at its worst for resume: the last snapshot sits `tail` events behind the
head, just under one snapshot interval, so its events must be read, decoded and folded
too. Building streams: events are appended in chunks as the exchanges come and folded
`tail` events behind, so no log is ever held whole in memory; reading for the replay
figures goes page by page for the same reason.

Each figure has plain `sqlite3` beside it on the same file: resuming is, at its floor,
one snapshot row and the tail's rows read and parsed as JSON (`raw_sqlite3_resume_ms`),
and reading a log is its rows read and parsed (`raw_sqlite3_read_events_per_s`). The
store does more (decoding into events, upcasting), and the ratio says how much more.
"""

from __future__ import annotations

import json
import random
import sqlite3
import statistics
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Generic, TypeVar

from showme.schema.events import Event
from showme.service.store import SnapshotPolicy, open_store, resume
from showme.service.store.port import JsonObject

S = TypeVar("S")
ExchangeMaker = Callable[[str, int, random.Random], list[Event]]
StartMaker = Callable[[str], Event]


@dataclass(frozen=True)
class LearnerFold(Generic[S]):
    """What the bench needs of a learner: its fold and how its state goes to JSON."""

    name: str
    initial: S
    evolve: Callable[[S, Event], S]
    dump: Callable[[S], JsonObject]
    load: Callable[[JsonObject], S]
    state_version: int = 1


CHUNK = 2000
"""Events per append while building, and per page while reading back."""
REPEATS = 5


def build_log(
    url: str,
    stream: str,
    length: int,
    tail: int,
    learner: LearnerFold[Any],
    start: StartMaker,
    make: ExchangeMaker,
) -> int:
    """A stream of at least `length` events, with a snapshot `tail` events behind its head;
    its length."""
    store = open_store(url, synchronous="NORMAL", policy=SnapshotPolicy(every=0))
    rng, state, turn = random.Random(length), learner.initial, 0
    session = stream.replace("/", "-")  # a session id is a plain name; a stream may nest
    pending: list[Event] = [start(session)]
    unfolded: deque[Event] = deque()
    written = 0
    while written + len(pending) < length:
        turn += 1
        pending += make(session, turn, rng)
        if len(pending) >= CHUNK:
            store.append(stream, written, pending)
            written += len(pending)
            unfolded.extend(pending)
            pending = []
            while len(unfolded) > tail + CHUNK:  # fold what can no longer be in the tail
                state = learner.evolve(state, unfolded.popleft())
    store.append(stream, written, pending)
    unfolded.extend(pending)
    total = written + len(pending)
    snap_at = max(1, total - tail)
    while total - len(unfolded) < snap_at:
        state = learner.evolve(state, unfolded.popleft())
    store.save_snapshot(stream, snap_at, learner.dump(state), state_version=learner.state_version)
    store.close()
    return total


def resume_ms(url: str, stream: str, learner: LearnerFold[Any], snapshot: bool) -> float:
    """The median ms to resume `stream`; with `snapshot`, refusing a figure that did not
    come through the snapshot (a resume that folded everything is no resume figure)."""
    store = open_store(url)
    times = []
    for _ in range(REPEATS if snapshot else 1):
        started = time.perf_counter()
        resumed = resume(
            store,
            stream,
            initial=learner.initial,
            evolve=learner.evolve,
            load_state=learner.load,
            state_version=learner.state_version,
            use_snapshot=snapshot,
        )
        times.append((time.perf_counter() - started) * 1000)
        if snapshot and resumed.snapshot_version is None:
            raise RuntimeError(f"resuming {stream} used no snapshot: it folded every event")
    store.close()
    return round(statistics.median(times), 2)


def raw_resume_ms(path: Path, stream: str) -> float:
    """Plain `sqlite3`'s resume: the newest snapshot row and the rows after it, parsed."""
    conn = sqlite3.connect(path)
    times = []
    for _ in range(REPEATS):
        started = time.perf_counter()
        version, state = conn.execute(
            "SELECT version, state FROM snapshots WHERE stream_id = ?"
            " ORDER BY version DESC LIMIT 1",
            (stream,),
        ).fetchone()
        json.loads(state)
        rows = conn.execute(
            "SELECT payload FROM events WHERE stream_id = ? AND stream_version > ?"
            " ORDER BY stream_version",
            (stream, version),
        )
        for (payload,) in rows:
            json.loads(payload)
        times.append((time.perf_counter() - started) * 1000)
    conn.close()
    return round(statistics.median(times), 3)


def read_and_fold(url: str, stream: str, learner: LearnerFold[Any]) -> dict[str, float]:
    """Events per second read and decoded by the store, and folded by the learner, page by
    page; and plain `sqlite3` reading and parsing the same rows."""
    store = open_store(url)
    read_s = fold_s = 0.0
    state, after, count = learner.initial, 0, 0
    while True:
        started = time.perf_counter()
        page = store.read(stream, after=after, limit=CHUNK)
        read_s += time.perf_counter() - started
        if not page:
            break
        started = time.perf_counter()
        for item in page:
            state = learner.evolve(state, item.event)
        fold_s += time.perf_counter() - started
        after, count = page[-1].stream_version, count + len(page)
    store.close()
    raw_s = _raw_read_s(url, stream)
    return {
        "replay_events_per_s": round(count / fold_s),
        "read_decode_events_per_s": round(count / read_s),
        "raw_sqlite3_read_events_per_s": round(count / raw_s),
        "read_store_over_raw": round(raw_s / read_s, 3),
    }


def _raw_read_s(url: str, stream: str) -> float:
    conn = sqlite3.connect(url.removeprefix("sqlite:///"))
    started = time.perf_counter()
    rows = conn.execute(
        "SELECT payload FROM events WHERE stream_id = ? ORDER BY stream_version", (stream,)
    )
    for (payload,) in rows:
        json.loads(payload)
    seconds = time.perf_counter() - started
    conn.close()
    return seconds


def resume_and_replay(
    folder: Path,
    learner: LearnerFold[Any],
    start: StartMaker,
    make: ExchangeMaker,
    lengths: tuple[int, ...],
    every: int,
    advance: Callable[[str], None],
) -> dict[str, Any]:
    """The resume figures of every length, and the read and fold figures of the longest."""
    path = folder / "resume.db"
    url = f"sqlite:///{path}"
    tail = every - 5  # the most a snapshot can lag: just under one snapshot interval
    figures: dict[str, dict[str, float]] = {
        "resume_ms": {},
        "raw_sqlite3_resume_ms": {},
        "resume_times_raw": {},
        "resume_ms_no_snapshot": {},
    }
    for length in lengths:
        advance(f"a log of {length:,} events")
        stream = f"bench-{length}"
        build_log(url, stream, length, tail, learner, start, make)
        ms, raw = resume_ms(url, stream, learner, True), raw_resume_ms(path, stream)
        figures["resume_ms"][str(length)] = ms
        figures["raw_sqlite3_resume_ms"][str(length)] = raw
        figures["resume_times_raw"][str(length)] = round(ms / raw, 2)
        figures["resume_ms_no_snapshot"][str(length)] = resume_ms(url, stream, learner, False)
    advance(f"reading and folding {max(lengths):,} events")
    replay = read_and_fold(url, f"bench-{max(lengths)}", learner)
    return {**figures, "resume_tail_events": tail, "snapshot_every": every, **replay}

"""The floor of a turn: what this machine allows a durable turn, measured beside the turns.

A durable turn cannot take less than one Zenoh round trip between two processes carrying
its payloads plus one commit of its rows at the store's durability. `showme bench turn`
measures that bare turn in the same run, in chunks between its sessions, and reports the
turns as multiples of it (`floor_ms`):

- The teacher's side opens a Zenoh client to a second Python process (a peer listening
  on loopback, as dialogd is) and sends an answer-sized query. The other side, on Zenoh's
  own thread, commits the turn's rows with plain `sqlite3` (its events, its session's
  row, a snapshot when the store's policy takes one; the rows encoded before any clock
  started: `plain_writer.py`, the floor of `showme bench store`) in a WAL file at
  `synchronous=FULL` in the temporary folder dialogd's scratch store uses, then puts a
  question-sized sample on a key the teacher subscribes to, and replies, as dialogd
  sends a question. The clock stops when the sample arrives. No decoding, no queue, no
  other work.
- Its parts: `floor_zenoh_ms`, the same trip without the commit, and `floor_sqlite_ms`,
  the commit as the other side timed it.

The bare turns come one after another as the bench's turns do (each commit follows a
round trip, never another commit): a disk's fsync costs several times more after a pause
than straight after another fsync, so commits timed back to back would set the floor too
low. The rows and payload sizes are those of the bench's own dialog, decided in each
process (the session engine on a memory store, the same start, seed and teacher).
"""

from __future__ import annotations

import argparse
import queue
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from types import TracebackType
from typing import Any

from showme.bus import Bus, wait_alive, wait_for_signal, zenoh_config
from showme.clients.bench.plain_writer import PlainWriter, PreparedExchange
from showme.clients.evaluation.sessions import local_engine
from showme.clients.simulated.teacher import SimulatedTeacher
from showme.schema.events import Event
from showme.schema.game import CONNECT4
from showme.schema.wire import AnswerQuestion, StartSession, encode
from showme.service.knowledge.snapshot import SNAPSHOT_VERSION, state_to_json
from showme.service.sessions.learners import load_learner
from showme.service.sessions.local import open_locally
from showme.service.store import StateSource
from showme.stack import endpoint, free_port

ANSWER_KEY = "showme-floor/answer"
QUESTION_KEY = "showme-floor/question"
ALIVE_KEY = "showme-floor/alive"
COMMIT, TRIP_ONLY = b"c", b"z"
"""The first byte of a query: commit a turn's rows before the question goes, or not."""


@dataclass(frozen=True)
class Dialog:
    """One session's turns as the bench's dialogd commits and sends them."""

    learner: str
    start: Event
    turns: list[tuple[int, list[Event], StateSource]]
    """(the stream's version before, the events committed, the state after) of each answer."""
    answer_bytes: int
    question_bytes: int


def decide_dialog(start: StartSession) -> Dialog:
    """The session `start` (its `session_id` set) with the simulated teacher (noise 0, its
    seed), in this process: what each answer commits, and the median payload sizes."""
    engine = local_engine()
    session_id = start.session_id or ""
    open_locally(engine, start)
    learner = start.learner
    first = next(iter(engine.store.read(learner))).event
    teacher = SimulatedTeacher(CONNECT4, seed=start.seed or 0, noise=0.0)
    turns, answers, questions = [], [], []
    while (live := engine.live.get(session_id)) is not None and live.ask is not None:
        ask = live.ask
        questions.append(len(encode(ask)))
        act = teacher.answer(ask)
        assert act is not None, "the simulated teacher always answers"
        answer = AnswerQuestion(
            correlation_id=ask.correlation_id, session_id=session_id, answer=act
        )
        answers.append(len(encode(answer)))
        version = engine.store.stream_version(learner)
        engine.handle(answer)
        events = [r.event for r in engine.store.read(learner, after=version)]
        done = engine.live.get(session_id)
        state = done.state if done is not None else load_learner(engine.store, learner)
        turns.append(
            (version, events, StateSource(SNAPSHOT_VERSION, partial(state_to_json, state)))
        )
    return Dialog(
        learner,
        first,
        turns,
        round(statistics.median(answers)),
        round(statistics.median(questions)),
    )


def fair_start(start: StartSession) -> StartSession:
    """`start` under a session id of its own, so its rows advance its session's row."""
    return start.model_copy(update={"session_id": start.session_id or "bench-floor"})


class Committer:
    """Plain `sqlite3` committing the dialog's turns one by one, the session again from
    its start (on a fresh file) once its turns are done."""

    def __init__(self, dialog: Dialog, folder: Path) -> None:
        self.dialog, self.folder = dialog, folder
        self._writer: PlainWriter | None = None
        self._prepared: list[PreparedExchange] = []
        self._next = 0

    def commit(self) -> float:
        """Commit the next turn; its ms."""
        if self._writer is None or self._next == len(self._prepared):
            self._fresh()
        assert self._writer is not None
        started = time.perf_counter()
        self._writer.write(self._prepared[self._next], encoded=True)
        self._next += 1
        return (time.perf_counter() - started) * 1e3

    def _fresh(self) -> None:
        self.close()
        for name in ("floor.db", "floor.db-wal", "floor.db-shm"):
            (self.folder / name).unlink(missing_ok=True)
        start = self.dialog.start
        self._writer = PlainWriter(self.folder / "floor.db", "FULL", self.dialog.learner, start)
        self._prepared = [self._writer.prepare(*turn) for turn in self.dialog.turns]
        self._next = 0

    def close(self) -> None:
        if self._writer is not None:
            self._writer.close()
            self._writer = None


class Floor:
    """The echo process and the client that times it; `chunk()` measures a few bare
    turns, so the chunks can take turns with the sessions measured."""

    def __init__(self, start: StartSession) -> None:
        start = fair_start(start)
        self.dialog = decide_dialog(start)
        where = endpoint(free_port())
        self._echo = subprocess.Popen(
            [sys.executable, "-m", "showme.clients.bench.floor", "--listen", where,
             "--start", start.model_dump_json()],
            stdin=subprocess.DEVNULL,
        )  # fmt: skip
        self._bus = Bus.open(zenoh_config(connect=[where]))
        self._arrived: queue.Queue[float] = queue.Queue()
        self._questions = self._bus.session.declare_subscriber(QUESTION_KEY, self._on_question)
        if not wait_alive(self._bus, ALIVE_KEY, 60):
            self.close()
            raise SystemExit("showme bench: the floor's echo process did not come up")
        self._padding = b"a" * (self.dialog.answer_bytes - 1)
        self.turn_ms: list[float] = []
        self.zenoh_ms: list[float] = []
        self.sqlite_ms: list[float] = []

    def _on_question(self, _sample: Any) -> None:
        self._arrived.put(time.perf_counter())

    def _trip(self, kind: bytes) -> tuple[float, bytes]:
        sent = time.perf_counter()
        replies = self._bus.session.get(ANSWER_KEY, payload=kind + self._padding, timeout=30.0)
        said = b"".join(bytes(r.ok.payload.to_bytes()) for r in replies if r.ok is not None)
        return (self._arrived.get(timeout=30.0) - sent) * 1e3, said

    def chunk(self, turns: int = 10) -> None:
        """`turns` bare durable turns, each followed by a trip without the commit."""
        for _ in range(turns):
            ms, said = self._trip(COMMIT)
            self.turn_ms.append(ms)
            self.sqlite_ms.append(float(said))
            self.zenoh_ms.append(self._trip(TRIP_ONLY)[0])

    def figures(self) -> dict[str, float]:
        return {
            "floor_ms": round(statistics.median(self.turn_ms), 3),
            "floor_zenoh_ms": round(statistics.median(self.zenoh_ms), 3),
            "floor_sqlite_ms": round(statistics.median(self.sqlite_ms), 3),
            "floor_samples": len(self.turn_ms),
            "answer_bytes": self.dialog.answer_bytes,
            "question_bytes": self.dialog.question_bytes,
        }

    def close(self) -> None:
        self._questions.undeclare()
        self._bus.close()
        self._echo.terminate()
        try:
            self._echo.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self._echo.kill()
            self._echo.wait()

    def __enter__(self) -> Floor:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        trace: TracebackType | None,
    ) -> None:
        self.close()


def serve(listen: str, start: StartSession) -> None:
    """The echo side: a peer listening on `listen` that takes each query on Zenoh's
    thread, commits the next turn's rows when asked to, puts a question-sized sample and
    replies with the commit's ms."""
    dialog = decide_dialog(start)
    question = b"q" * dialog.question_bytes
    with tempfile.TemporaryDirectory(prefix="bench-floor-") as scratch:
        committer = Committer(dialog, Path(scratch))
        bus = Bus.open(zenoh_config(listen=[listen]))
        session = bus.session

        def on_query(query: Any) -> None:
            payload = query.payload
            kind = b"" if payload is None else bytes(payload.to_bytes())[:1]
            ms = committer.commit() if kind == COMMIT else 0.0
            session.put(QUESTION_KEY, question)
            query.reply(query.key_expr, repr(ms).encode())
            query.drop()

        bus.serve_raw(ANSWER_KEY, on_query)
        bus.declare_alive(ALIVE_KEY)
        try:
            wait_for_signal()
        finally:
            bus.close()
            committer.close()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="the echo side of showme bench turn's floor")
    parser.add_argument("--listen", required=True)
    parser.add_argument("--start", required=True, help="the session's StartSession, as JSON")
    args = parser.parse_args(argv)
    serve(args.listen, StartSession.model_validate_json(args.start))
    return 0


if __name__ == "__main__":
    sys.exit(main())

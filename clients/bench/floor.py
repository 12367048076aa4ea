"""The floor of a turn: what this machine allows a durable turn, measured beside the turns.

A durable turn cannot take less than one Zenoh round trip between two processes carrying
its payloads plus one commit of its rows at the store's durability, so `showme bench
turn` measures both in the same run, in chunks between its sessions, and reports the
turns as multiples of their sum (`floor_ms`):

- `zenoh_ms`: the teacher's side opens a Zenoh client to a second Python process (a peer
  listening on loopback, as dialogd is) and sends an answer-sized query; the other side,
  on Zenoh's own thread, puts a question-sized sample on a key the teacher subscribes to
  and replies, as dialogd sends a question; the clock stops when the sample arrives. No
  decoding, no queue, no work: the messaging alone.
- `sqlite_ms`: one transaction of plain `sqlite3` writing a turn's rows (its events, its
  session's row, a snapshot when the store's policy takes one) with the rows encoded
  before the clock starts, in a WAL file at `synchronous=FULL` in the temporary folder
  dialogd's scratch store uses (`plain_writer.py`, the floor of `showme bench store`).

The turns and their payloads are the bench's own dialog decided in this process (the
session engine on a memory store, the same start, seed and teacher), so the rows and
sizes are those of the sessions measured. Each figure is a median over its chunks.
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


@dataclass(frozen=True)
class Dialog:
    """One session's turns as the bench's dialogd commits and sends them."""

    exchanges: list[PreparedExchange]
    answer_bytes: int
    question_bytes: int


def decide_dialog(start: StartSession, writer: PlainWriter) -> Dialog:
    """The session `start` with the simulated teacher (noise 0, its seed), in process: each
    answer's committed rows prepared for `writer`, and the median payload sizes."""
    engine = local_engine()
    session_id = start.session_id or ""
    open_locally(engine, start)
    teacher = SimulatedTeacher(CONNECT4, seed=start.seed or 0, noise=0.0)
    learner, exchanges = start.learner, []
    answers: list[int] = []
    questions: list[int] = []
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
        dump = partial(state_to_json, state)
        exchanges.append(writer.prepare(version, events, StateSource(SNAPSHOT_VERSION, dump)))
    return Dialog(exchanges, round(statistics.median(answers)), round(statistics.median(questions)))


def writer_for(folder: Path, start: StartSession) -> PlainWriter:
    """Plain `sqlite3` on a fresh WAL file at `synchronous=FULL`, its stream begun as the
    store begins a session's (`start` names its session, so the turns' rows advance it)."""
    engine = local_engine()
    open_locally(engine, start)
    first = next(iter(engine.store.read(start.learner))).event
    return PlainWriter(folder / "floor.db", "FULL", start.learner, first)


class Floor:
    """The echo process, the client that times it, and plain `sqlite3`; `chunk()` measures
    a few of each, so the chunks can take turns with the sessions measured."""

    def __init__(self, start: StartSession) -> None:
        self._start = start.model_copy(update={"session_id": start.session_id or "bench-floor"})
        start = self._start
        self._scratch = tempfile.TemporaryDirectory(prefix="bench-floor-")
        self._writer = writer_for(Path(self._scratch.name), start)
        self.dialog = decide_dialog(start, self._writer)
        where = endpoint(free_port())
        self._echo = subprocess.Popen(
            [sys.executable, "-m", "showme.clients.bench.floor", "--listen", where,
             "--question-bytes", str(self.dialog.question_bytes)],
            stdin=subprocess.DEVNULL,
        )  # fmt: skip
        self._bus = Bus.open(zenoh_config(connect=[where]))
        self._arrived: queue.Queue[float] = queue.Queue()
        self._questions = self._bus.session.declare_subscriber(QUESTION_KEY, self._on_question)
        if not wait_alive(self._bus, ALIVE_KEY, 60):
            self.close()
            raise SystemExit("showme bench: the floor's echo process did not come up")
        self._answer = b"a" * self.dialog.answer_bytes
        self._next = 0
        self.zenoh_ms: list[float] = []
        self.sqlite_ms: list[float] = []

    def _on_question(self, _sample: Any) -> None:
        self._arrived.put(time.perf_counter())

    def _zenoh_trip(self) -> float:
        sent = time.perf_counter()
        for _reply in self._bus.session.get(ANSWER_KEY, payload=self._answer, timeout=10.0):
            pass
        return (self._arrived.get(timeout=10.0) - sent) * 1e3

    def chunk(self, trips: int = 20, commits: int = 10) -> None:
        """`trips` Zenoh round trips and `commits` turn commits, timed one by one."""
        self.zenoh_ms += [self._zenoh_trip() for _ in range(trips)]
        exchanges = self.dialog.exchanges
        for _ in range(commits):
            if self._next == len(exchanges):  # the session again, on a stream of its own
                self._writer.close()
                self._writer = writer_for(self._fresh_file(), self._start)
                self._next = 0
            started = time.perf_counter()
            self._writer.write(exchanges[self._next], encoded=True)
            self.sqlite_ms.append((time.perf_counter() - started) * 1e3)
            self._next += 1

    def _fresh_file(self) -> Path:
        """The folder with the file gone: the session is written again from its start."""
        folder = Path(self._scratch.name)
        for name in ("floor.db", "floor.db-wal", "floor.db-shm"):
            (folder / name).unlink(missing_ok=True)
        return folder

    def figures(self) -> dict[str, float]:
        zenoh = statistics.median(self.zenoh_ms)
        sqlite = statistics.median(self.sqlite_ms)
        return {
            "floor_ms": round(zenoh + sqlite, 3),
            "floor_zenoh_ms": round(zenoh, 3),
            "floor_sqlite_ms": round(sqlite, 3),
            "floor_samples": len(self.zenoh_ms),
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
        self._writer.close()
        self._scratch.cleanup()

    def __enter__(self) -> Floor:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        trace: TracebackType | None,
    ) -> None:
        self.close()


def serve(listen: str, question_bytes: int) -> None:
    """The echo side: a peer listening on `listen` that answers each query on Zenoh's
    thread with a question-sized sample and a reply."""
    bus = Bus.open(zenoh_config(listen=[listen]))
    question = b"q" * question_bytes
    session = bus.session

    def on_query(query: Any) -> None:
        session.put(QUESTION_KEY, question)
        query.reply(query.key_expr, b"ok")
        query.drop()

    bus.serve_raw(ANSWER_KEY, on_query)
    bus.declare_alive(ALIVE_KEY)
    try:
        wait_for_signal()
    finally:
        bus.close()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="the echo side of showme bench turn's floor")
    parser.add_argument("--listen", required=True)
    parser.add_argument("--question-bytes", type=int, required=True)
    args = parser.parse_args(argv)
    serve(args.listen, args.question_bytes)
    return 0


if __name__ == "__main__":
    sys.exit(main())

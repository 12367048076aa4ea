"""A question goes out only once the exchange before it is committed, on a real SQLite
file (nothing durable is weakened by a faster turn path).

The file is read by a connection of its own (plain sqlite3, as another process would)
at the very moment the engine publishes each question: a transaction not yet committed
is invisible to it, so a question published before its exchange's COMMIT returned would
find that exchange missing.
"""

from __future__ import annotations

import contextlib
import sqlite3
import time
from pathlib import Path

from showme.clients.simulated.teacher import SimulatedTeacher
from showme.schema.game import CONNECT4
from showme.schema.wire import AskQuestion, StartSession
from showme.service.sessions.engine import SessionEngine
from showme.service.sessions.local import open_locally, teach_locally
from showme.service.sessions.ports import CountingSessionIds, MemoryPublisher
from showme.service.store import EventStore, open_store


def _exchanges_on_disk(db: Path, session_id: str) -> int:
    with contextlib.closing(sqlite3.connect(db)) as conn:
        query = "SELECT count(*) FROM events WHERE session_id = ? AND type = 'TurnExchanged'"
        return int(conn.execute(query, (session_id,)).fetchone()[0])


class CheckingPublisher(MemoryPublisher):
    """Keeps, with each question's turn, the exchanges another connection finds then."""

    def __init__(self, db: Path) -> None:
        super().__init__()
        self.db = db
        self.on_disk: list[tuple[int, int]] = []

    def question(self, owner: str, ask: AskQuestion) -> None:
        self.on_disk.append((ask.turn, _exchanges_on_disk(self.db, ask.session_id)))
        super().question(owner, ask)


def _engine(store: EventStore, publisher: MemoryPublisher) -> SessionEngine:
    return SessionEngine(
        store, robot=None, publisher=publisher, clock=time.perf_counter, ids=CountingSessionIds()
    )


def _start(engine: SessionEngine, learner: str, seed: int) -> str:
    start = StartSession(learner=learner, game="connect4", policy="best", seed=seed)
    return open_locally(engine, start).session_id


def test_every_question_finds_the_exchange_before_it_committed(tmp_path: Path) -> None:
    db = tmp_path / "order.db"
    store = open_store(f"sqlite:///{db}")
    publisher = CheckingPublisher(db)
    engine = _engine(store, publisher)
    for seed in range(3):
        session_id = _start(engine, f"learner-{seed}", seed)
        teach_locally(engine, session_id, SimulatedTeacher(CONNECT4, seed=seed, noise=0.0))
    store.close()
    assert len(publisher.on_disk) > 20
    # question t follows exchanges 0..t-1: all of them are in the file when it goes out
    assert all(on_disk == turn for turn, on_disk in publisher.on_disk), publisher.on_disk

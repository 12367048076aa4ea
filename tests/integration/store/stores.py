"""What the store tests share: a learner's name, its logs, and the store factory's shape."""

from __future__ import annotations

import random
from typing import Protocol

from synthetic import exchange, session_started

from showme.schema.events import Event
from showme.service.store import EventStore, SnapshotPolicy

LEARNER = "learner/ada/connect4"


def session_log(session_id: str, turns: int, seed: int = 0) -> list[Event]:
    rng = random.Random(seed)
    log: list[Event] = [session_started(session_id, learner="ada")]
    for turn in range(1, turns + 1):
        log += exchange(session_id, turn, rng)
    return log


class StoreFactory(Protocol):
    """Opens the store called `name` of one adapter, empty at its first opening. Opening a
    name again gives another handle on the same data (another connection to the database;
    in memory, the one store of this process). The fixture closes every store it opened."""

    kind: str

    def __call__(
        self, name: str = "main", *, policy: SnapshotPolicy | None = None
    ) -> EventStore: ...

"""Resume a learner: its latest usable snapshot plus the events after it, folded.

The fold is a parameter so the store never learns what a learner is: the learning core
passes its `evolve`, its initial state and how to read a state back from JSON. A
snapshot whose `state_version` differs from the one asked for is ignored (the state's
format changed) and the whole stream is folded instead; that is always correct, only
slower.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Generic, TypeVar

from showme.schema.events import Event
from showme.service.store.port import JsonObject, Recorder

S = TypeVar("S")


@dataclass(frozen=True)
class Resumed(Generic[S]):
    state: S
    version: int
    """The stream version the state is at: pass it as `expected_version` to append."""
    snapshot_version: int | None
    events_folded: int


def resume(
    store: Recorder,
    stream_id: str,
    *,
    initial: S,
    evolve: Callable[[S, Event], S],
    load_state: Callable[[JsonObject], S],
    state_version: int = 1,
    use_snapshot: bool = True,
) -> Resumed[S]:
    """The learner state of `stream_id` now, and the version it is at."""
    state, version, snapshot_version = initial, 0, None
    snapshot = store.latest_snapshot(stream_id) if use_snapshot else None
    if snapshot is not None and snapshot.state_version == state_version:
        state, version = load_state(snapshot.state), snapshot.version
        snapshot_version = snapshot.version
    recorded = store.read(stream_id, after=version)
    for item in recorded:
        state = evolve(state, item.event)
    if recorded:
        version = recorded[-1].stream_version
    return Resumed(state, version, snapshot_version, len(recorded))

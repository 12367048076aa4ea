"""A learner read from the store and written back: always through its latest snapshot.

A learner is one stream named by the learner (a robot's knowledge of one game); its
sessions are intervals inside it. Loading folds the events after the newest usable
snapshot; committing appends one batch in one transaction and hands the store the state
after it, which becomes a snapshot when one is due.
"""

from __future__ import annotations

from collections.abc import Sequence

from showme.schema.events import Event
from showme.service.knowledge.learner import LearnerState, evolve
from showme.service.knowledge.snapshot import SNAPSHOT_VERSION, state_from_json, state_to_json
from showme.service.store import Recorder, Resumed, StateSource, resume


def resume_learner(store: Recorder, learner: str) -> Resumed[LearnerState]:
    """The learner's state now, with how it was found (which snapshot, how many events
    folded after it)."""
    return resume(
        store,
        learner,
        initial=LearnerState(),
        evolve=evolve,
        load_state=state_from_json,
        state_version=SNAPSHOT_VERSION,
    )


def load_learner(store: Recorder, learner: str) -> LearnerState:
    """The learner's state now (a new, empty state when it has no stream yet)."""
    return resume_learner(store, learner).state


def commit(
    store: Recorder, learner: str, state: LearnerState, events: Sequence[Event]
) -> LearnerState:
    """Append `events` after `state` (optimistically: a writer who came first wins) and
    return the state they lead to."""
    after = state
    for event in events:
        after = evolve(after, event)
    snapshot = StateSource(SNAPSHOT_VERSION, lambda: state_to_json(after))
    store.append(learner, state.version, list(events), state=snapshot)
    return after

"""Persistent teaching sessions: the learner lives in the event store between sessions.

A learner is one stream (a robot's knowledge of one game, named by the learner), and a session is
an interval inside it. A new session starts from everything learned before; a session that
was interrupted (started, never paused or finished) is resumed: its last committed exchange
is where it stands, and the question that was in flight is asked again, because the next
question is a pure function of the folded state. Each exchange with all its belief updates
is one append, one transaction.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from typing import Any

from showme.schema.events import Event, SessionResumed
from showme.service.dialog.runner import Teacher, exchanges, start_events
from showme.service.knowledge.learner import LearnerState, evolve
from showme.service.knowledge.snapshot import SNAPSHOT_VERSION, state_from_json, state_to_json
from showme.service.store import EventStore, resume


class LearnerMismatchError(ValueError):
    """The learner exists but is not what the command asked for."""


def stream_id(learner: str) -> str:
    """The learner's stream: the same name dialogd uses, so both reach the same knowledge."""
    return learner


@dataclass
class Learner:
    """A learner read back from the store, with the version to append after."""

    stream: str
    state: LearnerState
    version: int

    @property
    def interrupted(self) -> bool:
        return self.state.status == "running"


def load_learner(
    store: EventStore, learner: str, game: str, *, use_snapshot: bool = True
) -> Learner:
    stream = stream_id(learner)
    resumed = resume(
        store,
        stream,
        initial=LearnerState(),
        evolve=evolve,
        load_state=state_from_json,
        state_version=SNAPSHOT_VERSION,
        use_snapshot=use_snapshot,
    )
    if resumed.state.game and resumed.state.game != game:
        raise LearnerMismatchError(
            f"learner {learner!r} learns {resumed.state.game}, not {game}: pick another name"
        )
    return Learner(stream=stream, state=resumed.state, version=resumed.version)


def commit(store: EventStore, learner: Learner, events: list[Event]) -> None:
    """Append one batch and fold it; the snapshot (when due) is the state after it."""
    state = learner.state
    for event in events:
        state = evolve(state, event)
    store.append(learner.stream, learner.version, events, state=lambda: state_to_json(state))
    learner.state = state
    learner.version += len(events)


def begin(
    store: EventStore,
    learner: Learner,
    *,
    name: str,
    game: str,
    policy: str,
    seed: int,
    params: Mapping[str, Any],
    teacher: str,
    session_id: str,
) -> str:
    """Resume the interrupted session, or start a new one; the session id in force."""
    if learner.interrupted:
        current = learner.state.session_id or session_id
        resumed = SessionResumed(session_id=current, reason="resumed after an interruption")
        commit(store, learner, [resumed])
        return current
    previous = learner.state.session_id
    events = start_events(
        session_id=session_id,
        learner=name,
        game=game,
        policy=policy,
        seed=seed,
        params=params,
        teacher=teacher,
        resumed_from=previous,
    )
    commit(store, learner, events)
    return session_id


def teach(
    store: EventStore,
    learner: Learner,
    teacher: Teacher,
    clock: Callable[[], float] | None = None,
    between_turns: Callable[[], None] | None = None,
) -> Iterator[list[Event]]:
    """Run the session on, committing each exchange before the next question is asked."""
    for _, events in exchanges(learner.state, teacher, clock):
        commit(store, learner, events)
        yield events
        if between_turns:
            between_turns()

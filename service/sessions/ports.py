"""What the session engine needs from the world, besides the event store and the robot
(`showme.service.store.EventStore`, `showme.schema.ports.Robot`): somewhere to publish,
a clock, and new session ids. dialogd passes Zenoh and the real clock; every in-process
path passes the memory adapters below, so both run the very same engine.
"""

from __future__ import annotations

import uuid
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

from showme.schema.wire import AskQuestion, CommittedEvent, SessionStatus

Clock = Callable[[], float]
"""Seconds on a monotonic clock: only differences are used (turn timings)."""


class Publisher(Protocol):
    """Where the engine tells the world what happened, after it is committed; `owner` is
    the identity whose keys it goes to (the learner's)."""

    def question(self, owner: str, ask: AskQuestion) -> None: ...

    def status(self, owner: str, status: SessionStatus) -> None: ...

    def committed(self, owner: str, event: CommittedEvent) -> None: ...


class SessionIds(Protocol):
    def new(self) -> str: ...


class RandomSessionIds:
    """`s-` and 12 hex digits: unique enough that two dialogds never collide."""

    def new(self) -> str:
        return f"s-{uuid.uuid4().hex[:12]}"


@dataclass
class CountingSessionIds:
    """`session-1`, `session-2`, ...: reproducible ids for recorded logs and tests."""

    prefix: str = "session-"
    count: int = 0

    def new(self) -> str:
        self.count += 1
        return f"{self.prefix}{self.count}"


@dataclass
class MemoryPublisher:
    """Keeps what was published (or only counts it, for `eval`'s thousands of sessions)."""

    keep: bool = True
    questions: list[AskQuestion] = field(default_factory=list)
    statuses: list[SessionStatus] = field(default_factory=list)
    events: list[CommittedEvent] = field(default_factory=list)

    def question(self, owner: str, ask: AskQuestion) -> None:
        if self.keep:
            self.questions.append(ask)

    def status(self, owner: str, status: SessionStatus) -> None:
        if self.keep:
            self.statuses.append(status)

    def committed(self, owner: str, event: CommittedEvent) -> None:
        if self.keep:
            self.events.append(event)

"""One teaching session: ask, hear, learn, until the policy finishes.

The runner is the loop around the pure manager. The teacher is a port (simulated,
terminal, or remote); the clock is passed in, so the core never reads the time itself.
Each exchange is yielded as one batch of events: the unit the store commits at once.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from typing import Any, Protocol

from showme.schema.acts import Finish, Question, TeacherAct
from showme.schema.events import Event, SessionFinished, SessionStarted
from showme.service.dialog.manager import decide_answer, decide_next_question, finish_reason
from showme.service.knowledge.learner import LearnerState, evolve


class Teacher(Protocol):
    kind: str

    def answer(self, question: Question) -> TeacherAct: ...


def start_events(
    *,
    session_id: str,
    learner: str,
    game: str,
    policy: str,
    seed: int,
    params: Mapping[str, Any],
    teacher: str,
    resumed_from: str | None = None,
) -> list[Event]:
    return [
        SessionStarted(
            session_id=session_id,
            learner=learner,
            game=game,
            policy=policy,
            seed=seed,
            params=dict(params),
            teacher=teacher,
            resumed_from=resumed_from,
        )
    ]


def exchanges(
    state: LearnerState, teacher: Teacher, clock: Callable[[], float] | None = None
) -> Iterator[tuple[LearnerState, list[Event]]]:
    """Run the session on from `state`, yielding each exchange's events and the state after."""
    while True:
        started = clock() if clock else 0.0
        question = decide_next_question(state)
        asked = clock() if clock else 0.0
        answer = teacher.answer(question)
        answered = clock() if clock else 0.0
        timings = (
            {"decide_ms": (asked - started) * 1e3, "answer_ms": (answered - asked) * 1e3}
            if clock
            else {}
        )
        events = decide_answer(state, question, answer, timings)
        if isinstance(question.act, Finish):
            reason = finish_reason(state)
            events.append(SessionFinished(session_id=state.session_id or "", reason=reason))
        for event in events:
            state = evolve(state, event)
        yield state, events
        if isinstance(question.act, Finish):
            return

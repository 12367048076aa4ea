"""The next question of a policy that reads nothing but the knowledge, decided once per
knowledge.

`best` weighs every candidate question (its boards, what a yes would make the rules
recognise) from the rules, their beliefs, what was asked and whether the teacher said there
is no other way to win: nothing else of the state (no draws, no turn count, no session).
Learners taught the same way reach the same knowledge (every Connect Four learner of
`showme eval` starts from nothing; dialogd teaches many learners of one game), so the
question is kept under that knowledge and decided again only for knowledge not seen
before. A policy joins `KNOWLEDGE_ONLY` only when that holds for it: a policy that draws,
or counts turns, must not. The memory is bounded (least recently used out first).
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable, Hashable
from typing import Generic, TypeVar

from showme.schema.acts import Question
from showme.service.knowledge.learner import LearnerState

KNOWLEDGE_ONLY = frozenset({"best"})
"""Policies whose choice is a function of `knowledge_key(state)` alone."""
MAX_KEPT = 1 << 12


def knowledge_key(state: LearnerState) -> Hashable:
    """Everything of the state such a policy may read, and its name."""
    rules = tuple(rule.key() for rule in state.rules)
    params = tuple(sorted(state.params.items()))
    return (
        state.policy,
        state.game,
        params,
        state.no_more_rules,
        state.doubted_no_more,
        state.asked,
        rules,
    )


class DecidedQuestions:
    """Questions by knowledge, at most `size` of them; safe to share between threads (a
    question is decided outside the lock, at worst twice, to the same value)."""

    def __init__(self, size: int = MAX_KEPT) -> None:
        self.size = size
        self._kept: OrderedDict[Hashable, Question] = OrderedDict()
        self._lock = threading.Lock()

    def get(self, state: LearnerState, decide: Callable[[LearnerState], Question]) -> Question:
        if state.policy not in KNOWLEDGE_ONLY:
            return decide(state)
        key = knowledge_key(state)
        with self._lock:
            question = self._kept.get(key)
            if question is not None:
                self._kept.move_to_end(key)
                return question
        question = decide(state)
        with self._lock:
            self._kept[key] = question
            if len(self._kept) > self.size:
                self._kept.popitem(last=False)
        return question


DECIDED = DecidedQuestions()

T = TypeVar("T")


class PerQuestion(Generic[T]):
    """What is worked out from a question (its boards as an exchange records them, the
    simulated teacher's verdict), kept by the question object itself: `DECIDED` hands the
    very same question to every learner that reaches its knowledge, so an evaluation's
    sessions ask it again and again, and hashing a question (or its boards) costs more
    than the answer. An entry holds its question, so no other object takes its id while
    it is kept; at most `size` entries, least recently used out first; thread-safe as
    `DecidedQuestions` is."""

    def __init__(self, size: int = 1 << 10) -> None:
        self.size = size
        self._kept: OrderedDict[tuple[int, Hashable], tuple[Question, T]] = OrderedDict()
        self._lock = threading.Lock()

    def get(self, question: Question, about: Hashable, work: Callable[[], T]) -> T:
        """`work()` for this question object and `about` (what else it depends on)."""
        key = (id(question), about)
        with self._lock:
            kept = self._kept.get(key)
            if kept is not None and kept[0] is question:
                self._kept.move_to_end(key)
                return kept[1]
        value = work()
        with self._lock:
            self._kept[key] = (question, value)
            if len(self._kept) > self.size:
                self._kept.popitem(last=False)
        return value

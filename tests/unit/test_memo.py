"""The questions kept per knowledge: a kept question is the one the policy would decide
now, for states reached by real sessions of several games; other policies are never kept;
the memory is bounded."""

from __future__ import annotations

from dataclasses import replace

import pytest

from showme.clients.simulated.sessions import run_session
from showme.schema.acts import Question
from showme.schema.events import TurnExchanged
from showme.service.dialog.manager import _policy_question
from showme.service.dialog.memo import DecidedQuestions, knowledge_key
from showme.service.knowledge.learner import LearnerState, evolve


def _states_before_each_question(game: str, seed: int, noise: float) -> list[LearnerState]:
    events = run_session(game, "best", seed, noise=noise).events
    states, state = [], LearnerState()
    for event in events:
        if isinstance(event, TurnExchanged) and state.turn > 0:
            states.append(state)
        state = evolve(state, event)
    return states


@pytest.mark.parametrize(
    ("game", "noise"), [("connect4", 0.0), ("connect4", 0.2), ("tictactoe", 0.0), ("quarto", 0.0)]
)
def test_a_kept_question_is_the_one_decided_now(game: str, noise: float) -> None:
    memo = DecidedQuestions()
    for seed in range(4):
        for state in _states_before_each_question(game, seed, noise):
            kept = memo.get(state, _policy_question)
            assert kept == _policy_question(state)
            # the same knowledge in another session of another learner: the same question
            other = replace(state, learner="other", session_id="x", seed=seed + 99, version=7)
            assert knowledge_key(other) == knowledge_key(state)
            assert memo.get(other, _policy_question) is kept


def test_other_knowledge_is_another_key() -> None:
    states = _states_before_each_question("connect4", 1, 0.0)
    keys = {knowledge_key(s) for s in states}
    assert len(keys) == len(states)  # every turn of a session knows something new
    first = states[1]
    assert knowledge_key(replace(first, params={**first.params, "p_u": 0.5})) != knowledge_key(
        first
    )


def test_policies_that_draw_are_never_kept_and_the_memory_is_bounded() -> None:
    calls: list[LearnerState] = []

    def decide(state: LearnerState) -> Question:
        calls.append(state)
        return _policy_question(state)

    states = _states_before_each_question("connect4", 2, 0.0)
    memo = DecidedQuestions(size=2)
    drawing = replace(states[1], policy="semi-random")
    memo.get(drawing, decide)
    memo.get(drawing, decide)
    assert len(calls) == 2
    for state in states:
        memo.get(state, decide)
    assert len(memo._kept) == 2
    calls.clear()
    memo.get(states[0], decide)  # long gone from a memory of two
    memo.get(states[-1], decide)  # still kept
    assert calls == [states[0]]


def test_the_order_beliefs_were_heard_in_is_knowledge() -> None:
    """What a question assumes depends on what was heard before what (`assumed_moves`),
    so the same beliefs heard in another order are other knowledge."""
    state = _states_before_each_question("connect4", 1, 0.0)[-1]
    rule = state.rules[0]
    assert len(rule.beliefs) > 1
    reordered = replace(rule, beliefs=dict(reversed(list(rule.beliefs.items()))))
    other = replace(state, rules=(reordered, *state.rules[1:]))
    assert dict(reordered.beliefs) == dict(rule.beliefs)
    assert knowledge_key(other) != knowledge_key(state)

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
from showme.service.dialog.policies import FIXED_POLICIES, policy_named
from showme.service.knowledge.learner import LearnerState, evolve


def _decided(state: LearnerState) -> Question:
    """The question the state's policy decides now, never kept."""
    return _policy_question(state, policy_named(state.policy, FIXED_POLICIES))


def _states_before_each_question(game: str, seed: int, noise: float) -> list[LearnerState]:
    events = run_session(game, "best", seed, noise=noise).events
    states, state = [], LearnerState()
    for event in events:
        if isinstance(event, TurnExchanged) and state.turn > 0:
            states.append(state)
        state = evolve(state, event)
    return states


@pytest.mark.slow
@pytest.mark.parametrize(
    ("game", "noise"), [("connect4", 0.0), ("connect4", 0.2), ("tictactoe", 0.0), ("quarto", 0.0)]
)
def test_a_kept_question_is_the_one_decided_now(game: str, noise: float) -> None:
    memo = DecidedQuestions()
    for seed in range(4):
        for state in _states_before_each_question(game, seed, noise):
            kept = memo.get(state, _decided)
            assert kept == _decided(state)
            # the same knowledge in another session of another learner: the same question
            other = replace(state, learner="other", session_id="x", seed=seed + 99, version=7)
            assert knowledge_key(other) == knowledge_key(state)
            assert memo.get(other, _decided) is kept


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
        return _decided(state)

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


def test_what_is_kept_per_question_is_kept_per_question_object_and_bounded() -> None:
    """`PerQuestion` answers from memory only for the very same question object and the
    same `about`; an equal question built anew is worked out again; two entries at most."""
    from showme.schema.acts import Finish, Start
    from showme.service.dialog.memo import PerQuestion

    kept: PerQuestion[int] = PerQuestion(size=2)
    calls: list[int] = []

    def work(value: int) -> int:
        calls.append(value)
        return value

    one, equal, other = Question(act=Start()), Question(act=Start()), Question(act=Finish())
    assert kept.get(one, "g", lambda: work(1)) == 1
    assert kept.get(one, "g", lambda: work(9)) == 1  # the same object: kept
    assert kept.get(equal, "g", lambda: work(2)) == 2  # equal, but another object
    assert kept.get(one, "h", lambda: work(3)) == 3  # about something else
    assert len(kept._kept) == 2
    assert kept.get(one, "g", lambda: work(4)) == 4  # pushed out by the two since
    assert kept.get(other, "g", lambda: work(5)) == 5
    assert calls == [1, 2, 3, 4, 5]


@pytest.mark.parametrize("game", ["connect4", "quarto", "gobblet"])
def test_kept_verdicts_and_words_are_the_ones_worked_out_now(game: str) -> None:
    """The simulated teacher's verdict and the robot's words, kept per question, are the
    true rules' verdict and the words said afresh, for every question `best` asks in
    sessions of several learners (kept questions among them)."""
    from showme.clients.simulated.teacher import SimulatedTeacher, true_answer
    from showme.service.dialog.manager import _spoken_robot, decide_next_question, spoken_question
    from showme.service.sessions.policy_file import shipped_policies

    judged = 0
    for seed in range(3):
        for state in _states_before_each_question(game, seed, 0.0):
            question = decide_next_question(state, shipped_policies())
            assert spoken_question(state, question) == _spoken_robot(state, question.act)
            if question.act.type not in ("RequestInfo", "RequestOtherPlayer"):
                continue
            teacher = SimulatedTeacher(state.spec)
            for _ in range(2):  # worked out, then kept
                assert teacher.judge(question) == true_answer(state.spec, question, 1)
            judged += 1
    assert judged > 5


@pytest.mark.slow
@pytest.mark.parametrize(("game", "noise"), [("connect4", 0.0), ("connect4", 0.3), ("quarto", 0.0)])
def test_what_a_rule_keeps_is_what_a_rule_built_anew_derives(game: str, noise: float) -> None:
    """A rule keeps what it derives from its beliefs and hands it on to the rule one belief
    away (`Rule.with_belief`); on the rules of real sessions, and on the rules one belief
    away from them (each belief they hold turned over, a new one heard), that is what the
    same rule built from its fields derives."""
    from showme.schema.events import BeliefValue
    from showme.service.knowledge.rules import Rule

    def fresh(rule: Rule) -> Rule:
        return Rule(rule.id, rule.player, rule.base, dict(rule.beliefs))

    yes, no = BeliefValue(p=1.0, confidence=1.0, yes=1), BeliefValue(p=0.0, confidence=1.0, no=1)
    asks = [[("translate", "All")], [("rotate", "All")], [("translate", "All"), ("rotate", "All")]]
    checked = 0
    for seed in range(3):
        for state in _states_before_each_question(game, seed, noise):
            spec = state.spec
            for rule in state.rules:
                for asked in asks:
                    rule.assumed_moves(asked)  # kept on the rule, to be handed on
                rule.moves()
                rule.recognised(spec)
                keys = [*rule.beliefs, ("property", "quantity"), ("rotate", "45")]
                for component, position in keys:
                    old = rule.belief(component, position)
                    value = no if old is not None and old.p > 0.5 else yes
                    changed = rule.with_belief(component, position, value)
                    anew = fresh(changed)
                    for asked in asks:
                        assert changed.assumed_moves(asked) == anew.assumed_moves(asked)
                    assert changed.moves() == anew.moves()
                    assert changed.recognised(spec) == anew.recognised(spec)
                    checked += 1
    assert checked > 50

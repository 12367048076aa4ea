"""Dialog policies: which candidate to ask next, or None to finish.

* `scripted`: the act sequence of the paper's section 4.3, each step matched against the
  generated action space (the script names act kinds, never boards or sentences).
* `semi-random`: the paper's: a random act type among those that can still add
  knowledge, then a random question of that type; single functions only.
* `visual`: the earlier robot: one demonstration, then only "is this a win?" questions
  on concrete boards, generalising by induction, at most 11 of them.
* `best`: the question with the most expected knowledge, compound ones included; stops
  when nothing is left to learn or a turn costs more than it can teach.
* `play`: the one learning turn a game left behind (`lessons`).
* `learned`: `best`'s greedy choice with its doubt of the teacher and its turn cost
  estimated from the dialog so far, by parameters learned in simulation (`learned_policy`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import replace

from showme.schema.acts import RequestInfo, RequestNewWinCondition
from showme.schema.events import BeliefValue
from showme.service.dialog.actions import (
    Candidate,
    is_open,
    prior_of,
    verbal_candidates,
    visual_candidates,
)
from showme.service.dialog.lessons import from_play
from showme.service.dialog.verification import Doubt, revisit, verification
from showme.service.kinds.registry import kind_of
from showme.service.knowledge.beliefs import update
from showme.service.knowledge.draws import SeededDraws
from showme.service.knowledge.learner import LearnerState
from showme.service.knowledge.rules import Rule, recognised_patterns

Policy = Callable[[LearnerState, SeededDraws], Candidate | None]

#: Section 4.3, as (act type, function kinds, win value).
PAPER_SCRIPT: tuple[tuple[str, tuple[str, ...], bool | None], ...] = (
    ("RequestNewWinCondition", (), None),
    ("RequestInfo", ("Permute",), None),
    ("RequestInfo", ("Translate",), None),
    ("RequestOtherPlayer", (), None),
    ("RequestNewWinCondition", (), None),
    ("RequestInfo", ("Rotate",), True),
    ("RequestInfo", ("WinProperty:quantity",), None),
)
VISUAL_LIMIT = 11
TURN_COST = 0.3
RESOLUTION_WEIGHT = {"pattern": 0.25}


def _kinds(candidate: Candidate) -> tuple[str, ...]:
    act = candidate.act
    if not isinstance(act, RequestInfo):
        return ()
    return tuple(kind_of(f).label(f) for f in act.functions)


def scripted(state: LearnerState, rng: SeededDraws) -> Candidate | None:
    step = state.turn - 1
    if step >= len(PAPER_SCRIPT):
        return None
    act_type, kinds, win_value = PAPER_SCRIPT[step]
    for candidate in verbal_candidates(state):
        if candidate.act.type == act_type and _kinds(candidate) == kinds:
            if isinstance(candidate.act, RequestInfo):
                return replace(
                    candidate, act=candidate.act.model_copy(update={"win_value": win_value})
                )
            return candidate
    asked = " ".join((act_type, *kinds))
    raise PolicyCannotRunError(
        f"the scripted policy is the paper's Connect Four dialog: in {state.spec.title} its "
        f"step {step + 1} ({asked}) cannot be asked; use best, semi-random or visual"
    )


def semi_random(state: LearnerState, rng: SeededDraws) -> Candidate | None:
    singles = [c for c in verbal_candidates(state) if not c.compound]
    if not singles:
        return None
    categories = sorted({c.category for c in singles})
    category = rng.choice(categories)
    return rng.choice([c for c in singles if c.category == category])


def visual(state: LearnerState, rng: SeededDraws) -> Candidate | None:
    if state.rules and state.turn > VISUAL_LIMIT + 1:
        return None
    if state.rules:
        options = [c for c in visual_candidates(state) if c.category == "visual"]
    else:
        options = visual_candidates(state)
    return options[0] if options else None


def _rules_after_yes(state: LearnerState, candidate: Candidate) -> tuple[Rule, ...]:
    """The rules as a yes would leave them (only the rules: a whole state is not needed)."""
    rules = list(state.rules)
    for e in candidate.effects:
        rule = rules[e.rule - 1]
        old = rule.belief(e.component, e.position)
        new = update(old or BeliefValue(), e.sign > 0, state.p_u * e.weight)
        rules[e.rule - 1] = rule.with_belief(e.component, e.position, new)
    return tuple(rules)


def expected_knowledge(
    state: LearnerState, candidate: Candidate, known_now: int | None = None
) -> float:
    """Expected gain: newly recognised patterns on a yes, plus settled components.
    `known_now`: how many patterns the rules recognise now, when the caller has counted
    them already (`best` counts once for all its candidates)."""
    if isinstance(candidate.act, RequestNewWinCondition):
        return 1.0 if not state.rules else 0.5
    rule = state.current_rule
    assert rule is not None
    p_yes = 1.0
    settled = 0.0
    for e in candidate.effects:
        if is_open(state, rule, (e.component, e.position)):
            p_yes *= prior_of(state, e.component, e.position)
            settled += RESOLUTION_WEIGHT.get(e.position, 1.0)
    before = len(state.recognised()) if known_now is None else known_now
    after = len(recognised_patterns(state.spec, _rules_after_yes(state, candidate)))
    gain_yes = abs(after - before) + settled  # a yes may also take patterns back
    gain_no = 0.0 if candidate.compound else settled
    return p_yes * gain_yes + (1 - p_yes) * gain_no


def best(state: LearnerState, rng: SeededDraws) -> Candidate | None:
    return greedy(state, TURN_COST, Doubt())


def greedy(state: LearnerState, turn_cost: float, doubt: Doubt) -> Candidate | None:
    """`best`'s choice for a turn cost and a doubt of the teacher: the question of most
    expected knowledge while it is worth `turn_cost`, a picture (`verification`, weighed
    by `doubt`) before a rule is left, else finish. `learned` sets both per dialog."""
    again = revisit(state)  # a demonstration known but for its features: doubt them first
    if again is not None:
        return again
    candidates = verbal_candidates(state)
    known_now = len(state.recognised()) if state.rules else 0
    scored = [(expected_knowledge(state, c, known_now), -i, c) for i, c in enumerate(candidates)]
    if not scored:
        return verification(state, doubt)
    value, _, choice = max(scored, key=lambda s: (s[0], s[1]))
    worth = choice if value > turn_cost else None
    if worth is None or isinstance(worth.act, RequestNewWinCondition):
        # Before leaving a rule: check what one answer settled and much depends on.
        return verification(state, doubt) or worth
    return worth


FIXED_POLICIES: dict[str, Policy] = {
    "scripted": scripted,
    "semi-random": semi_random,
    "visual": visual,
    "best": best,
    "play": from_play,
}
"""The policies that need nothing but the state; `learned` needs its numbers too."""
POLICIES: tuple[str, ...] = (*FIXED_POLICIES, "learned")
"""Every policy's name, as a session names it."""


def policy_table(learned: Policy) -> dict[str, Policy]:
    """Every policy by name, `learned` as given (`learned_policy.learned_with` of the
    numbers the edge read from the policy file)."""
    return {**FIXED_POLICIES, "learned": learned}


class UnknownPolicyError(ValueError):
    pass


class PolicyCannotRunError(ValueError):
    """A policy asked to run a game it cannot: the message says which step and why."""


def policy_named(name: str, table: Mapping[str, Policy]) -> Policy:
    try:
        return table[name]
    except KeyError:
        choices = ", ".join(table)
        raise UnknownPolicyError(f"unknown policy {name!r}: choose one of {choices}") from None

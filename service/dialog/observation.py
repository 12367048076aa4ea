"""The dialog as the learned policy's environment sees it: a fixed action catalogue (a
question kind x component per slot, finish first) and an observation vector over it.

This is the interface of the Gymnasium environment the learned policy is trained in
(`clients/training/dialog_env.py`): the observation is the belief state and the dialog
so far as features, the action a slot, masked where no such question can be asked. It is
a pure function of the folded state, so the same state always shows the same vector.
Slots hold `best`'s own candidates (its pick marked, its verification picture in a slot
of its own) and *verification* questions (a component settled by one unsurprising answer,
asked again).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from showme.schema.acts import RequestInfo, RequestNewWinCondition, RequestOtherPlayer
from showme.schema.functions import Function, Permute, Rotate, Translate, WinProperty
from showme.service.dialog.actions import (
    Candidate,
    doubtful,
    effects_of,
    prior_of,
    verbal_candidates,
)
from showme.service.dialog.evidence import evidence
from showme.service.dialog.policies import TURN_COST, expected_knowledge
from showme.service.dialog.verification import revisit, verification
from showme.service.kinds.registry import kind_of
from showme.service.knowledge.beliefs import resolved
from showme.service.knowledge.learner import LearnerState

#: The action catalogue: slot 0 is Finish, then a question kind x component each.
SLOTS: tuple[str, ...] = (
    "finish",
    "new_rule",
    "other_player",
    "translate",
    "rotate",
    "permute",
    "property:quantity",
    "property:longer",
    "property:pattern",
    "property:feature",
    "property:either",
    "property:shared",
    "property:as_before",
    "compound:shift",
    "compound:other_player",
    "verify:other_player",
    "verify:translate",
    "verify:rotate",
    "verify:permute",
    "verify:property",
    "verify:picture",
)
SLOT_INDEX = {name: i for i, name in enumerate(SLOTS)}
#: Per slot: present, expected knowledge (squashed), worth a turn to best, best's pick,
#: the prior of a yes, answers already heard about it (/3).
SLOT_FEATURES = ("present", "knowledge", "worth_a_turn", "best_pick", "prior_yes", "heard")
#: The dialog so far: bias, turn, rules, contradictions, answers against the prior,
#: answers heard, the share of them that were yes (a yes-sayer's is 1), "no more ways to
#: win" heard, best's top value.
GLOBAL_FEATURES = (
    "bias",
    "turn",
    "rules",
    "contradictions",
    "against_prior",
    "answers",
    "yes_share",
    "no_more_rules",
    "top_knowledge",
)
OBS_SIZE = len(GLOBAL_FEATURES) + len(SLOTS) * len(SLOT_FEATURES)


@dataclass(frozen=True)
class Observation:
    """What the policy sees: the vector, and the candidate behind each present slot."""

    vector: tuple[float, ...]
    candidates: tuple[Candidate | None, ...]


def _squash(x: float) -> float:
    return x / (1.0 + x)


def slot_of(candidate: Candidate) -> str:
    """The catalogue slot of a candidate question (verification ones are made here)."""
    act = candidate.act
    if isinstance(act, RequestNewWinCondition):
        return "new_rule"
    if isinstance(act, RequestOtherPlayer):
        return "other_player"
    assert isinstance(act, RequestInfo)
    if candidate.compound:
        adds = any(kind_of(f).adds_other_piece for f in act.functions)
        return "compound:other_player" if adds else "compound:shift"
    f = act.functions[0]
    return kind_of(f).slot(f)


def _heard(candidate: Candidate, state: LearnerState) -> int:
    """Answers already heard about the components a candidate asks about."""
    total = 0
    for e in candidate.effects:
        value = state.rule(e.rule).belief(e.component, e.position)
        if value is not None:
            total += value.yes + value.no
    return total


def verification_candidates(state: LearnerState) -> list[Candidate]:
    """Components of the current rule settled by one answer that was not a surprise:
    asking once more is how a wrong answer that looked plausible is caught. A second
    answer that disagrees makes the component doubtful, and `verbal_candidates` then
    offers the third question that settles it."""
    rule = state.current_rule
    if rule is None:
        return []
    functions: list[Function] = [Translate(), Rotate(), Permute()]
    functions += [WinProperty(feature=name) for name in state.spec.property_features]
    acts: list[RequestInfo | RequestOtherPlayer] = [
        RequestInfo(player=rule.player, rule=rule.id, functions=(f,)) for f in functions
    ]
    acts.append(RequestOtherPlayer(player=rule.player, rule=rule.id))
    found = []
    for act in acts:
        effects = effects_of(state, act)
        key = (effects[0].component, effects[0].position)
        value = rule.belief(*key)
        if value is None or not resolved(value) or value.yes + value.no != 1:
            continue
        if doubtful(state, key, value):
            continue  # already open: `verbal_candidates` asks it again
        found.append(Candidate(act, f"verify:{key[0]}", effects))
    return found


def observe(state: LearnerState) -> Observation:
    """The observation vector and the candidate behind each slot (None: slot masked)."""
    questions = verbal_candidates(state)
    known_now = len(state.recognised()) if state.rules else 0
    values = [expected_knowledge(state, c, known_now) for c in questions]
    best_index = max(range(len(values)), key=lambda i: (values[i], -i)) if values else -1
    top = values[best_index] if values else 0.0
    worth = questions[best_index] if values and top > TURN_COST else None
    # `best` checks with a picture before it leaves a rule (or says goodbye), or right
    # after a demonstration known but for its features (`revisit`): that picture is then
    # its pick, in a slot of its own.
    picture = revisit(state)
    if picture is None and (worth is None or isinstance(worth.act, RequestNewWinCondition)):
        picture = verification(state)
    best_finishes = worth is None and picture is None
    slots: list[Candidate | None] = [None] * len(SLOTS)
    blocks = [[0.0] * len(SLOT_FEATURES) for _ in SLOTS]
    chosen_value = [-1.0] * len(SLOTS)

    def put(slot: str, candidate: Candidate | None, value: float, pick: bool, prior: float) -> None:
        i = SLOT_INDEX[slot]
        if value <= chosen_value[i] and not pick:
            return  # several candidates of one kind: the one worth most stands for it
        slots[i] = candidate
        chosen_value[i] = value
        heard = _heard(candidate, state) if candidate else 0
        worth = float(value > TURN_COST)
        blocks[i] = [1.0, _squash(value), worth, float(pick), prior, min(heard, 3) / 3]

    put("finish", None, 0.0, best_finishes, 0.0)
    for i, (candidate, value) in enumerate(zip(questions, values, strict=True)):
        prior = 1.0
        for e in candidate.effects:
            prior *= prior_of(state, e.component, e.position)
        pick = i == best_index and worth is not None and picture is None
        put(slot_of(candidate), candidate, value, pick, prior)
    if picture is not None:
        put("verify:picture", picture, 0.0, True, 1.0)
    for candidate in verification_candidates(state):
        e = candidate.effects[0]
        put(candidate.category, candidate, 0.0, False, prior_of(state, e.component, e.position))
    contradictions, against, answers, yeses = evidence(state)
    head = (
        1.0,
        min(state.turn, 40) / 20,
        min(len(state.rules), 10) / 5,
        min(contradictions, 3) / 3,
        min(against, 3) / 3,
        min(answers, 40) / 20,
        yeses / answers if answers else 0.0,
        float(state.no_more_rules),
        _squash(top),
    )
    vector = head + tuple(x for block in blocks for x in block)
    return Observation(vector, tuple(slots))


def mask(vector: Sequence[float]) -> list[bool]:
    """Which slots can be chosen: finish always, a question when its slot is present."""
    start = len(GLOBAL_FEATURES)
    width = len(SLOT_FEATURES)
    return [i == 0 or vector[start + i * width] > 0.5 for i in range(len(SLOTS))]

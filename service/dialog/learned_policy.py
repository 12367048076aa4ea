"""`learned`: a dialog policy whose question values were learned offline in simulation.

`best` is greedy with hand-set priors and a fixed turn cost. This policy scores the same
candidates (and `best`'s picture that checks a rule before it is left, `verification`),
plus *verification* questions (a settled component asked once more), with a
linear Q-function over features of the belief state and of the dialog so far: best's own
expected knowledge and choice, the prior, the question's kind, the turn, and a running
estimate of how reliable the teacher is (answers that contradicted each other, answers
against the prior). The weights come from `showme train-policy`, which runs the dialog as
a Gymnasium environment against the simulated teacher (`clients/simulated/dialog_env.py`)
and is rewarded by the true rules; the file it writes ships with the package.

The observation is a fixed-size vector: a global block, then one block per slot of a fixed
action catalogue (question kind x component, finish first). The same `observe` builds it
here at inference and in the environment during training, so the two cannot drift. It is
a pure function of the folded state, so replay draws the same questions.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache
from importlib import resources
from pathlib import Path

from showme.schema.acts import RequestInfo, RequestNewWinCondition, RequestOtherPlayer
from showme.schema.functions import Function, Permute, Rotate, Translate, WinProperty
from showme.service.dialog.actions import (
    Candidate,
    doubtful,
    effects_of,
    prior_of,
    verbal_candidates,
)
from showme.service.dialog.policies import TURN_COST, expected_knowledge
from showme.service.dialog.verification import revisit, verification
from showme.service.knowledge.beliefs import resolved
from showme.service.knowledge.draws import SeededDraws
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
#: Groups of slots whose value is let depend on the dialog so far.
GROUPS = ("finish", "new_rule", "ask", "reask", "verify")
OBS_SIZE = len(GLOBAL_FEATURES) + len(SLOTS) * len(SLOT_FEATURES)
Q_SIZE = len(GLOBAL_FEATURES) + len(SLOTS) + len(SLOT_FEATURES) + len(GROUPS) * len(GLOBAL_FEATURES)
WEIGHTS_FILE = "learned_policy.json"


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
        kinds = {f.kind for f in act.functions}
        return "compound:other_player" if "AddPiece" in kinds else "compound:shift"
    f = act.functions[0]
    if f.kind == "Translate":
        return "translate"
    if f.kind == "Rotate":
        return "rotate"
    if f.kind == "Permute":
        return "permute"
    if f.kind == "ReplacePieces":
        return "property:either"
    assert isinstance(f, WinProperty)
    if f.feature in ("quantity", "longer", "pattern", "shared", "as_before"):
        return f"property:{f.feature}"
    return "property:feature"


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


def _reliability(state: LearnerState) -> tuple[int, int, int, int]:
    """(contradictions, answers against the prior, answers, yeses) over every yes/no
    heard."""
    contradictions = against = answers = yeses = 0
    for rule in state.rules:
        for (component, position), value in rule.beliefs.items():
            if component == "coordinate":
                continue
            answers += value.yes + value.no
            yeses += value.yes
            contradictions += bool(value.yes and value.no)
            prior = prior_of(state, component, position)
            against += value.no if prior > 0.5 else value.yes if prior < 0.5 else 0
    return contradictions, against, answers, yeses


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
    contradictions, against, answers, yeses = _reliability(state)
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


def _group(slot: int, vector: Sequence[float]) -> int:
    name = SLOTS[slot]
    if name == "finish":
        return 0
    if name == "new_rule":
        return 1
    if name.startswith("verify:"):
        return 4
    heard = vector[len(GLOBAL_FEATURES) + slot * len(SLOT_FEATURES) + 5]
    return 3 if heard > 0 else 2


def q_features(vector: Sequence[float], slot: int) -> list[float]:
    """The linear Q-function's inputs for one slot: the dialog so far (the state's value,
    the same for every slot, which lets the rest be the slot's advantage), the slot
    itself, its block, and the dialog so far again for the slot's group (finish, new rule,
    ask, ask again, verify)."""
    g = len(GLOBAL_FEATURES)
    w = len(SLOT_FEATURES)
    onehot = [0.0] * len(SLOTS)
    onehot[slot] = 1.0
    block = list(vector[g + slot * w : g + (slot + 1) * w])
    crossed = [0.0] * (len(GROUPS) * g)
    start = _group(slot, vector) * g
    crossed[start : start + g] = vector[:g]
    return list(vector[:g]) + onehot + block + crossed


def imitation_weights() -> tuple[float, ...]:
    """Weights that choose exactly what `best` chooses: its pick, or finish when it would
    finish. Training starts from here, so the first policy it improves on is `best`."""
    weights = [0.0] * Q_SIZE
    weights[len(GLOBAL_FEATURES) + len(SLOTS) + SLOT_FEATURES.index("best_pick")] = 1.0
    return tuple(weights)


def decisions(vector: Sequence[float]) -> list[int]:
    """The slots the policy chooses among: finish, `best`'s pick, and verifying what was
    heard. What to ask next stays `best`'s; what is learned is when to stop and when to
    check (tried on every allowed slot, the learned choice of question mostly added
    turns: a linear fit of rare small gains has false positives)."""
    g = len(GLOBAL_FEATURES)
    w = len(SLOT_FEATURES)
    pick = SLOT_FEATURES.index("best_pick")
    allowed = mask(vector)
    return [
        slot
        for slot, ok in enumerate(allowed)
        if ok
        and (slot == 0 or SLOTS[slot].startswith("verify:") or vector[g + slot * w + pick] > 0.5)
    ]


def choose(vector: Sequence[float], weights: Sequence[float]) -> int:
    """The slot of `decisions` with the highest value (ties: the lower slot)."""
    best_slot, best_value = 0, float("-inf")
    for slot in decisions(vector):
        value = sum(a * b for a, b in zip(q_features(vector, slot), weights, strict=True))
        if value > best_value + 1e-12:
            best_slot, best_value = slot, value
    return best_slot


class PolicyFileError(ValueError):
    """A policy file that is not one `showme train-policy` wrote for this catalogue."""


def read_weights(path: Path | None = None) -> tuple[float, ...]:
    """The weights of a policy file (the shipped one by default), checked against the
    catalogue so a file from another feature layout is refused, not misread."""
    if path is None:
        text = resources.files("showme.service.dialog").joinpath(WEIGHTS_FILE).read_text()
    else:
        text = path.read_text()
    data = json.loads(text)
    if data.get("slots") != list(SLOTS) or data.get("q_size") != Q_SIZE:
        raise PolicyFileError(f"{path or WEIGHTS_FILE}: not a policy for this action catalogue")
    weights = tuple(float(x) for x in data["weights"])
    if len(weights) != Q_SIZE:
        raise PolicyFileError(f"{path or WEIGHTS_FILE}: {len(weights)} weights, not {Q_SIZE}")
    return weights


@cache
def shipped_weights() -> tuple[float, ...]:
    return read_weights()


def learned(state: LearnerState, rng: SeededDraws) -> Candidate | None:
    observation = observe(state)
    slot = choose(observation.vector, shipped_weights())
    return observation.candidates[slot]

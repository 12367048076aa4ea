"""The communicative action space, generated from the game spec and current knowledge.

Nothing here is a fixed list of questions: each candidate is a Table 5 act instantiated
with the functions of Tables 2-4 that make sense for the current rule and that can still
add knowledge (a component not yet settled, a board set that is not empty). Each carries
its `effects`: which belief positions the answer moves, by how much, and which way.
Compound questions join one ChangeDisk and one ShiftBoard function, or two ShiftBoard
functions (a natural extension of Table 5); only a "yes" to a compound is informative.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from itertools import combinations

from showme.schema.acts import RequestInfo, RequestNewWinCondition, RequestOtherPlayer, RobotAct
from showme.schema.events import BeliefValue
from showme.schema.functions import Function
from showme.service.kinds.add_piece import ANYWHERE
from showme.service.kinds.base import Effect
from showme.service.kinds.registry import kind_of, kinds, prior_family
from showme.service.knowledge.beliefs import resolved
from showme.service.knowledge.denotation import denote, free_features_of, pictures
from showme.service.knowledge.geometry import Pattern
from showme.service.knowledge.learner import LearnerState
from showme.service.knowledge.rules import GAME_LEVEL, Recognised, Rule
from showme.service.knowledge.showing import shows_a_board

#: The function every compound with the other player's piece adds, built once: a value.
ADD_PIECE = ANYWHERE
#: Where the compounds stand among the verbal questions: after every single one.
COMPOUNDS = 1000

__all__ = ["Candidate", "Effect"]


@dataclass(frozen=True)
class Candidate:
    act: RobotAct
    category: str
    effects: tuple[Effect, ...] = ()
    compound: bool = False


def _component(f: Function) -> tuple[str, str]:
    return kind_of(f).key(f)


def effects_of(state: LearnerState, act: RobotAct) -> tuple[Effect, ...]:
    """Which belief positions an answer to `act` moves: the one mapping used both to rank
    questions and to learn from their answers."""
    if isinstance(act, RequestOtherPlayer):
        return (Effect(act.rule, "other_player", "no_effect"),)
    if not isinstance(act, RequestInfo):
        return ()
    if not act.visual:
        return tuple(Effect(act.rule, *_component(f)) for f in act.functions)
    if pictures(act):
        return _pictured_effects(state, act)
    f = act.functions[0]
    return kind_of(f).visual_effects(f, act.rule)


def _pictured_effects(state: LearnerState, act: RequestInfo) -> tuple[Effect, ...]:
    """A picture that checks beliefs (`verification`): "yes, that is a win" says yes to
    each, except to a free feature (a changed feature that still wins is a free one)."""
    free = free_features_of(state, act)
    return tuple(e for f in act.functions for e in kind_of(f).picture_effects(f, act.rule, free))


def prior_of(state: LearnerState, component: str, position: str) -> float:
    """What the robot expects before it asks (`GameSpec.priors`, by function family)."""
    named = ("quantity", "pattern", "longer")
    family = {"property": position if position in named else "feature"}.get(component, component)
    return state.spec.prior(prior_family(component) or family)


def doubtful(state: LearnerState, key: tuple[str, str], value: BeliefValue | None) -> bool:
    """Worth hearing once more: one answer against what the robot expected, or answers
    that disagree with no two on one side yet. A teacher may be wrong: a surprise is
    checked before it changes everything, and a contradiction is settled by a third."""
    if value is None or not resolved(value):
        return False
    if value.yes and value.no:
        return max(value.yes, value.no) < 2
    expected = prior_of(state, *key)
    surprising = (value.no == 1 and expected > 0.5) or (value.yes == 1 and expected < 0.5)
    return value.yes + value.no == 1 and surprising


def is_open(state: LearnerState, rule: Rule, key: tuple[str, str]) -> bool:
    if key in GAME_LEVEL:
        holder = state.game_belief_rule(*key)
        value = holder.belief(*key) if holder else None
        return not state.game_resolved(*key) or doubtful(state, key, value)
    if key[0] == "property" and key[1] != "as_before" and rule.carries_features():
        return False  # its features are carried from the first rule
    value = rule.belief(*key)
    return not resolved(value) or doubtful(state, key, value)


@lru_cache(maxsize=1 << 12)
def _request(player: int, rule: int, functions: tuple[Function, ...]) -> RequestInfo:
    """The same few questions are weighed turn after turn: each built (validated) once."""
    return RequestInfo(player=player, rule=rule, functions=functions)


def _question(
    state: LearnerState,
    rule: Rule,
    functions: tuple[Function, ...],
    opened: dict[tuple[str, str], bool],
) -> Candidate | None:
    """The candidate asking `functions` about `rule`, if it can add knowledge; `opened`
    keeps `is_open` per component for one reading of the candidates (the compounds ask
    again what the single questions asked)."""
    act = _request(rule.player, rule.id, functions)
    if len(functions) > 1 and (rule.id, act.formal()) in state.asked:
        return None  # a compound is asked once; a single one until its belief is settled
    # Whether the components are open is asked first: it costs nothing, while whether the
    # question shows anything builds its boards (a settled question's are never needed).
    for f in functions:
        key = _component(f)
        is_it = opened.get(key)
        if is_it is None:
            is_it = opened[key] = is_open(state, rule, key)
        if not is_it:
            return None
    if not _shows_something_new(state, rule, functions):
        return None
    effects = effects_of(state, act)
    category = "property" if functions[0].family == "property" else functions[0].family
    return Candidate(act, category, effects, compound=len(functions) > 1)


def _shows_something_new(state: LearnerState, rule: Rule, functions: tuple[Function, ...]) -> bool:
    """The question's boards exist and are not just the demonstration itself (Permute is
    about the order of placing the very same board). A compound with AddPiece shows
    something when its shift does and the other player has somewhere to play, which spares
    building every one of its boards just to ask whether there are any."""
    shifts = tuple(f for f in functions if not kind_of(f).adds_other_piece)
    if len(shifts) < len(functions) and shifts:
        other = _other_player(rule.player, rule.id)
        return _shows_something_new(state, rule, shifts) and bool(denote(state, other)[0])
    permute_alone = len(functions) == 1 and kind_of(functions[0]).about_the_base
    act = _request(rule.player, rule.id, functions)
    return shows_a_board(state, act, other_than_base=not permute_alone)


def _generalising(state: LearnerState, rule: Rule) -> tuple[Function, ...]:
    """The ShiftBoard functions that can show something new about this rule, alone or
    together: a row that cannot turn where it stands may still turn once moved."""
    spec = state.spec
    return _shift_functions(rule.base, spec.rows, spec.cols)


@lru_cache(maxsize=1 << 12)
def _shift_functions(base: Pattern, rows: int, cols: int) -> tuple[Function, ...]:
    """`_generalising` of a base, which is all it depends on: asked every turn, worked out
    once per demonstration (each ShiftBoard kind says whether it can show something)."""
    return tuple(f for kind in kinds() if (f := kind.generalising(base, rows, cols)) is not None)


@lru_cache(maxsize=1 << 10)
def _other_player(player: int, rule: int) -> RequestOtherPlayer:
    return RequestOtherPlayer(player=player, rule=rule)


@lru_cache(maxsize=256)
def _in_order(recognised: frozenset[Recognised]) -> tuple[Recognised, ...]:
    """What the robot recognises, sorted, as "show me a new way to win" says it: the
    same set (a rule keeps it) comes back turn after turn, and sorting it is not free."""
    return tuple(sorted(recognised))


def verbal_candidates(state: LearnerState) -> list[Candidate]:
    found: list[Candidate] = []
    if not state.no_more_rules:
        # Built without validating `known` again: sorted tuples of (cell, code) pairs made
        # here from the rules; validating thousands of them was a tenth of a Quarto turn.
        known = _in_order(state.recognised())
        found.append(Candidate(RequestNewWinCondition.model_construct(known=known), "new_rule"))
    rule = state.current_rule
    if rule is None:
        return found
    shifts = _generalising(state, rule)
    other = _other_player(rule.player, rule.id)
    if is_open(state, rule, ("other_player", "no_effect")) and denote(state, other)[0]:
        found.append(Candidate(other, "other_player", effects_of(state, other)))
    ranked = [group for kind in kinds() for group in kind.verbal(state, rule, shifts)]
    # Table 5's compounds: two ShiftBoard functions, or the other player's piece and one.
    ranked += [(COMPOUNDS, pair) for pair in combinations(shifts, 2)]
    ranked += [(COMPOUNDS, (ADD_PIECE, f)) for f in shifts]
    groups = [functions for _, functions in sorted(ranked, key=lambda group: group[0])]
    opened: dict[tuple[str, str], bool] = {}
    for functions in groups:
        candidate = _question(state, rule, functions, opened)
        if candidate is not None:
            found.append(candidate)
    return found


def _visual(state: LearnerState, rule: Rule, function: Function) -> Candidate:
    act = RequestInfo(
        player=rule.player, rule=rule.id, functions=(function,), win_value=True, visual=True
    )
    return Candidate(act, "visual", effects_of(state, act))


def visual_candidates(state: LearnerState) -> list[Candidate]:
    """Concrete "is this a win?" boards about the current rule: shifted, reduced, opposed."""
    rule = state.current_rule
    if rule is None:
        return [Candidate(RequestNewWinCondition(), "new_rule")]
    found = [
        _visual(state, rule, f)
        for kind in kinds()
        if kind.visual_gate is not None and is_open(state, rule, kind.visual_gate)
        for f in kind.visual(state, rule)
    ]
    return [
        c for c in found if (rule.id, c.act.formal()) not in state.asked and denote(state, c.act)[0]
    ]

"""The learner's win predicate for both players: what the fold of its events says wins.

* The patterns are what its rules recognise (`LearnerState.recognised`): the closure of
  each demonstrated pattern under the shifts it believes, free features as wildcards.
* Both players: the robot was taught one player's wins; a-priori it knows that the game
  treats the players alike (the spec gives each the same kind of pieces), so every pattern
  also wins for the other player with that player's pieces. In Quarto the pieces are
  shared and a pattern wins for whoever completes it.
* Quantity: when the robot has been told that the number of pieces does not matter
  (quantity denied), a pattern short of one piece also wins for it.
* Order: when it has been told that the order matters (any-order denied), a pattern wins
  only when built in the order of its cells.
* Other player: when it has been told that the other player has no effect on a win, its
  pieces count even once covered (only Gobblet covers pieces); told that the other
  player can undo a win, or never asked, it reads what the board shows on top.

A belief never asked about keeps the reading of the demonstration as shown: full
patterns, any order, final once reached.
"""

from __future__ import annotations

from showme.schema.game import GameSpec
from showme.service.knowledge.beliefs import believed, denied, resolved
from showme.service.knowledge.learner import LearnerState
from showme.service.play.position import MoveRules
from showme.service.play.predicate import SpecPattern, WinPredicate


def _game_denied(state: LearnerState, component: str, position: str) -> bool:
    rule = state.game_belief_rule(component, position)
    return rule is not None and denied(rule.belief(component, position))


def _game_believed(state: LearnerState, component: str, position: str) -> bool:
    rule = state.game_belief_rule(component, position)
    return (
        rule is not None
        and resolved(rule.belief(component, position))
        and believed(rule.belief(component, position))
    )


def mirrored(spec: GameSpec, pattern: SpecPattern) -> SpecPattern:
    """The same pattern with the other player's pieces (owner feature swapped)."""
    if spec.owner_feature is None:
        return pattern
    index = spec.feature_index(spec.owner_feature)
    first, second = (p.owns or "" for p in spec.players)
    swap = {first: second, second: first}

    def other(code: str) -> str:
        return code[:index] + swap.get(code[index], code[index]) + code[index + 1 :]

    return tuple((cell, other(code)) for cell, code in pattern)


def short_of_one(pattern: SpecPattern) -> list[SpecPattern]:
    return [pattern[:i] + pattern[i + 1 :] for i in range(len(pattern))] if len(pattern) > 1 else []


def patterns_by_player(spec: GameSpec, patterns: list[SpecPattern]) -> dict[int, list[SpecPattern]]:
    """Split patterns by the player whose pieces they show (all players, for shared ones)."""
    found: dict[int, list[SpecPattern]] = {p.id: [] for p in spec.players}
    if spec.owner_feature is None:
        for player in found:
            found[player] = list(patterns)
        return found
    index = spec.feature_index(spec.owner_feature)
    owner = {p.owns: p.id for p in spec.players}
    for pattern in patterns:
        owners = {code[index] for _, code in pattern}
        if len(owners) == 1 and next(iter(owners)) in owner:
            found[owner[next(iter(owners))]].append(pattern)
    return found


def learned_patterns(state: LearnerState) -> list[SpecPattern]:
    spec = state.spec
    patterns = sorted(state.recognised())
    both = sorted({q for p in patterns for q in (p, mirrored(spec, p))})
    if _game_denied(state, "property", "quantity"):
        both = sorted({*both, *(q for p in both for q in short_of_one(p))})
    return both


def learned_predicate(state: LearnerState, rules: MoveRules | None = None) -> WinPredicate:
    """The robot's win predicate, from its beliefs alone."""
    spec = state.spec
    rules = rules or MoveRules(spec)
    return WinPredicate.of(
        rules,
        patterns_by_player(spec, learned_patterns(state)),
        ordered=_game_denied(state, "permute", "any_order"),
        reads_covered=spec.stacking and _game_believed(state, "other_player", "no_effect"),
    )

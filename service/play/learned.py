"""The learner's win predicate for both players: what the fold of its events says wins.

* The patterns are what its rules recognise (`LearnerState.recognised`): the closure of
  each demonstrated pattern under the shifts it believes, free features as wildcards, and
  what its beliefs about the game add there (a denied "the number matters" lets one piece
  fewer win, a denied "the other player has no effect" bans the other player's pieces from
  the cells that lengthen a line, a denied "longer lines win too" bans its own).
* Both players: the robot was taught one player's wins; a-priori it knows that the game
  treats the players alike (the spec gives each the same kind of pieces), so every pattern
  also wins for the other player with that player's pieces. In Quarto the pieces are
  shared and a pattern wins for whoever completes it.
* Order: when it has been told that the order matters (any-order denied), a pattern wins
  only when built in the order of its cells.

A belief never asked about keeps the reading of the demonstration as shown.
"""

from __future__ import annotations

from showme.schema.game import GameSpec
from showme.service.knowledge.beliefs import denied
from showme.service.knowledge.learner import LearnerState
from showme.service.play.position import MoveRules
from showme.service.play.predicate import NOT, SpecPattern, WinPredicate


def _game_denied(state: LearnerState, component: str, position: str) -> bool:
    rule = state.game_belief_rule(component, position)
    return rule is not None and denied(rule.belief(component, position))


def mirrored(spec: GameSpec, pattern: SpecPattern) -> SpecPattern:
    """The same pattern with the other player's pieces (owner feature swapped)."""
    if spec.owner_feature is None:
        return pattern
    index = spec.feature_index(spec.owner_feature)
    first, second = (p.owns or "" for p in spec.players)
    swap = {first: second, second: first}

    def other(code: str) -> str:
        prefix, body = (NOT, code[1:]) if code.startswith(NOT) else ("", code)
        return prefix + body[:index] + swap.get(body[index], body[index]) + body[index + 1 :]

    return tuple(sorted((cell, other(code)) for cell, code in pattern))


def patterns_by_player(spec: GameSpec, patterns: list[SpecPattern]) -> dict[int, list[SpecPattern]]:
    """Split patterns by the player whose pieces they want (all players, for shared ones)."""
    found: dict[int, list[SpecPattern]] = {p.id: [] for p in spec.players}
    if spec.owner_feature is None:
        for player in found:
            found[player] = list(patterns)
        return found
    index = spec.feature_index(spec.owner_feature)
    owner = {p.owns: p.id for p in spec.players}
    for pattern in patterns:
        owners = {code[index] for _, code in pattern if not code.startswith(NOT)}
        if len(owners) == 1 and next(iter(owners)) in owner:
            found[owner[next(iter(owners))]].append(pattern)
    return found


def learned_patterns(state: LearnerState) -> list[SpecPattern]:
    spec = state.spec
    patterns = sorted(state.recognised())
    return sorted({q for p in patterns for q in (p, mirrored(spec, p))})


def learned_predicate(state: LearnerState, rules: MoveRules | None = None) -> WinPredicate:
    """The robot's win predicate, from its beliefs alone."""
    spec = state.spec
    rules = rules or MoveRules(spec)
    return WinPredicate.of(
        rules,
        patterns_by_player(spec, learned_patterns(state)),
        ordered=_game_denied(state, "permute", "any_order"),
    )

"""The reference player: the robot's own search, with the true rules as its predicate.

It lives here, with the simulated teacher, because it reads the true rules; at equal depth
it is what the robot would be with full knowledge, so a score of one half against it
means that what the robot learned is as good at the board as the truth.
"""

from __future__ import annotations

from showme.clients.simulated.rules import true_patterns
from showme.schema.game import GameSpec
from showme.service.play.players import SearchPlayer
from showme.service.play.position import MoveRules
from showme.service.play.predicate import WinPredicate


def reference_predicate(spec: GameSpec, rules: MoveRules | None = None) -> WinPredicate:
    rules = rules or MoveRules(spec)
    return WinPredicate.of(rules, {p.id: true_patterns(spec, p.id) for p in spec.players})


def reference_player(spec: GameSpec, depth: int, name: str = "reference") -> SearchPlayer:
    rules = MoveRules(spec)
    return SearchPlayer.of(name, rules, reference_predicate(spec, rules), depth)

"""Win rules (hypotheses): a demonstrated base pattern and its belief vector (eq. 1).

What a rule recognises follows from its beliefs alone: the positional closure of its
base under the ShiftBoard functions it believes (see `extension`), with every piece
feature it believes irrelevant written as a wildcard. The robot's win predicate is the
union over all rules.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from functools import lru_cache

from showme.schema.events import BeliefValue
from showme.schema.game import WILDCARD, GameSpec, game_spec
from showme.service.knowledge.beliefs import believed, denied
from showme.service.knowledge.extension import Moves, closure
from showme.service.knowledge.geometry import Pattern

BeliefKey = tuple[str, str]
Recognised = tuple[tuple[int, str], ...]


@dataclass(frozen=True)
class Rule:
    id: int
    player: int
    base: Pattern
    beliefs: Mapping[BeliefKey, BeliefValue] = field(default_factory=dict)

    def belief(self, component: str, position: str) -> BeliefValue | None:
        return self.beliefs.get((component, position))

    def with_belief(self, component: str, position: str, value: BeliefValue) -> Rule:
        beliefs = dict(self.beliefs)
        beliefs[(component, position)] = value
        return replace(self, beliefs=beliefs)

    def moves(self) -> Moves:
        offsets = set()
        angles = set()
        for (component, position), value in self.beliefs.items():
            if not believed(value) or position == "All":
                continue
            if component == "translate":
                d_row, d_col = (int(v) for v in position.split(","))
                offsets.add((d_row, d_col))
            elif component == "rotate":
                angles.add(int(position))
        return Moves(
            translate_all=believed(self.belief("translate", "All")),
            offsets=frozenset(offsets),
            rotate_all=believed(self.belief("rotate", "All")),
            angles=frozenset(angles),
        )

    def free_features(self, spec: GameSpec) -> frozenset[str]:
        return frozenset(
            f.name for f in spec.piece_features() if denied(self.belief("property", f.name))
        )

    def members(self, spec: GameSpec) -> frozenset[Pattern]:
        return closure(self.base, self.moves(), spec.rows, spec.cols)

    def either_value(self, spec: GameSpec) -> frozenset[str]:
        """Features whose value may change, all pieces alike, and still win."""
        return frozenset(
            f.name
            for f in spec.piece_features()
            if believed(self.belief("property", f"{f.name}:either"))
        )

    def recognised(self, spec: GameSpec) -> frozenset[Recognised]:
        return _recognised(
            spec.name, self.base, self.moves(), self.free_features(spec), self.either_value(spec)
        )


@lru_cache(maxsize=1 << 14)
def _recognised(
    game: str, base: Pattern, moves: Moves, free: frozenset[str], either: frozenset[str]
) -> frozenset[Recognised]:
    spec = game_spec(game)
    indices = sorted(spec.feature_index(name) for name in free)
    members = closure(base, moves, spec.rows, spec.cols)
    found = {generalise(m.key(), indices) for m in members}
    for name in sorted(either):
        index = spec.feature_index(name)
        found |= {with_value(p, index, v) for p in found for v in spec.feature(name).values}
    return frozenset(found)


def with_value(pieces: Recognised, index: int, value: str) -> Recognised:
    """The pattern with one feature set to `value` in every piece."""
    return tuple((cell, code[:index] + value + code[index + 1 :]) for cell, code in pieces)


def generalise(pieces: Recognised, free_indices: list[int]) -> Recognised:
    if not free_indices:
        return pieces
    out = []
    for cell, piece in pieces:
        chars = list(piece)
        for index in free_indices:
            chars[index] = WILDCARD
        out.append((cell, "".join(chars)))
    return tuple(out)


def recognised_patterns(spec: GameSpec, rules: tuple[Rule, ...]) -> frozenset[Recognised]:
    found: set[Recognised] = set()
    for rule in rules:
        found |= rule.recognised(spec)
    return frozenset(found)


def piece_matches(spec_code: str, piece: str) -> bool:
    return all(s in (WILDCARD, p) for s, p in zip(spec_code, piece, strict=True))


def recognises_board(tops: Mapping[int, str], patterns: frozenset[Recognised]) -> bool:
    """The robot's win predicate on what a board shows (the top piece of every cell)."""
    return any(
        all(cell in tops and piece_matches(code, tops[cell]) for cell, code in pattern)
        for pattern in patterns
    )

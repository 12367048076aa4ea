"""ReplacePieces (Table 4, RemovePiece then AddPiece at every cell): every piece swapped
for one with another value of a feature, the same for all."""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache
from typing import TYPE_CHECKING

from showme.schema.board import Board
from showme.schema.functions import Function, ReplacePieces
from showme.schema.game import GameSpec
from showme.service.kinds.base import Group, Kind
from showme.service.knowledge.beliefs import believed
from showme.service.knowledge.geometry import Pattern, Placement
from showme.service.knowledge.variations import (
    Denotation,
    any_other,
    boards_of,
    realized,
    replaced,
)

if TYPE_CHECKING:
    from showme.service.knowledge.learner import LearnerState
    from showme.service.knowledge.rules import Rule


@lru_cache(maxsize=256)
def replace_pieces(feature: str) -> ReplacePieces:
    """The function, built (validated) once: it is weighed turn after turn."""
    return ReplacePieces(feature=feature)


def _shared_relevant(state: LearnerState, rule: Rule) -> list[str]:
    """Features that matter for this rule and that all its pieces share: the ones whose
    other value is worth asking about."""
    spec = state.spec
    names = []
    for feature in spec.piece_features():
        index = spec.feature_index(feature.name)
        shared = len({code[index] for _, code in rule.base.pieces}) == 1
        if shared and believed(rule.belief("property", feature.name)):
            names.append(feature.name)
    return names


class ReplacePiecesKind(Kind[ReplacePieces]):
    name = "ReplacePieces"
    component = "property"
    rank = 40
    pictured = True

    def key(self, f: ReplacePieces) -> tuple[str, str]:
        return "property", f"{f.feature}:either"

    def own_denotation(
        self, f: ReplacePieces, spec: GameSpec, base: Pattern, free: frozenset[str]
    ) -> Denotation:
        return tuple(boards_of(spec, replaced(spec, base, f.feature))), "all"

    def picture_groups(
        self, f: ReplacePieces, spec: GameSpec, placed: Pattern, free: frozenset[str]
    ) -> Sequence[Sequence[Sequence[Placement]]]:
        return [replaced(spec, placed, f.feature)]

    def own_shows(
        self,
        f: ReplacePieces,
        spec: GameSpec,
        base: Pattern,
        free: frozenset[str],
        shown: Board | None,
    ) -> bool:
        return any_other(realized(spec, replaced(spec, base, f.feature)), shown)

    def verbal(self, state: LearnerState, rule: Rule, shifts: Sequence[Function]) -> list[Group]:
        return [(self.rank, (replace_pieces(name),)) for name in _shared_relevant(state, rule)]

    def slot(self, f: ReplacePieces) -> str:
        return "property:either"

    def clause(self, spec: GameSpec, f: ReplacePieces, mine: str) -> str:
        return f"{mine} all had another {f.feature}, the same for all of them"

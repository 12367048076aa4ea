"""RemovePiece (Table 4): one of the pattern's pieces taken away."""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from typing import TYPE_CHECKING

from showme.schema.acts import Claim
from showme.schema.board import Board
from showme.schema.functions import Function, RemovePiece
from showme.schema.game import GameSpec
from showme.service.kinds.base import SINGLE_BOARD, Effect, Group, Kind
from showme.service.knowledge.geometry import Pattern, Placement
from showme.service.knowledge.variations import boards_of, reduced

if TYPE_CHECKING:
    from showme.service.knowledge.learner import LearnerState
    from showme.service.knowledge.rules import Rule


class RemovePieceKind(Kind[RemovePiece]):
    name = "RemovePiece"
    component = "property"
    visual_gate = ("property", "quantity")

    def key(self, f: RemovePiece) -> tuple[str, str]:
        return "property", "quantity"

    def change(
        self,
        f: RemovePiece,
        spec: GameSpec,
        patterns: Sequence[Pattern],
        boards: list[Board],
        claim: Claim,
        player: int,
        visual: bool,
    ) -> tuple[list[Board], Claim]:
        candidates = [r for p in patterns for r in reduced(p, f.position)]
        like = patterns[0] if patterns else None
        return boards_of(spec, candidates, like=like), "all" if visual else "none"

    def lazy_change(
        self, f: RemovePiece, patterns: Iterator[Pattern]
    ) -> Iterable[Sequence[Placement]]:
        return (r for p in patterns for r in reduced(p, f.position))

    def verbal(self, state: LearnerState, rule: Rule, shifts: Sequence[Function]) -> list[Group]:
        return []  # asked as "do I need every one?" (`WinProperty(quantity)`)

    def visual(self, state: LearnerState, rule: Rule) -> list[RemovePiece]:
        return [RemovePiece(position=cell) for cell in rule.base.cells]

    def visual_effects(self, f: RemovePiece, rule: int) -> tuple[Effect, ...]:
        return (Effect(rule, "property", "quantity", SINGLE_BOARD, sign=-1),)

    def clause(self, spec: GameSpec, f: RemovePiece, mine: str) -> str:
        return f"I take one of {mine} away"

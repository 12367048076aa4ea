"""Permute (Table 3): the same pieces placed in another order."""

from __future__ import annotations

from typing import ClassVar

from showme.schema.functions import Permute
from showme.schema.game import GameSpec
from showme.service.kinds.base import Kind
from showme.service.kinds.words import Sentence
from showme.service.knowledge.geometry import Pattern

PERMUTE = Permute()


class PermuteKind(Kind[Permute]):
    name = "Permute"
    component = "permute"
    rank = 20
    about_the_base = True
    shows_orders = True
    meanings: ClassVar[dict[str, str]] = {"any_order": "any order wins"}

    def key(self, f: Permute) -> tuple[str, str]:
        return "permute", "any_order"

    def generalising(self, base: Pattern, rows: int, cols: int) -> Permute:
        return PERMUTE  # every demonstration was placed in some order

    def clause(self, spec: GameSpec, f: Permute, mine: str) -> str:
        if spec.owner_feature is None:
            return f"{mine} are placed in any order"
        return f"I place {mine} in any order"

    def sentence(self, spec: GameSpec, f: Permute, mine: str, alone: bool) -> Sentence | None:
        if not alone:
            return None
        return Sentence(
            f"Does it matter in which order I put {mine} on the board?",
            "Yes, the order matters.",
            "No, any order ends in a win.",
            yes_means_win=False,
        )

"""Translate (Table 2): the pattern moved by an offset, or to every place it fits (All)."""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar

from showme.schema.functions import Translate
from showme.schema.game import GameSpec
from showme.service.kinds.base import INDUCTION, Effect, Kind
from showme.service.kinds.rotate import turns_somewhere
from showme.service.kinds.words import Sentence, steps
from showme.service.knowledge.extension import Moves, closure
from showme.service.knowledge.geometry import Pattern, offsets, translate

if TYPE_CHECKING:
    from showme.service.knowledge.learner import LearnerState
    from showme.service.knowledge.rules import Rule

TRANSLATE = Translate()
MOVES = Moves(translate_all=True)


class TranslateKind(Kind[Translate]):
    name = "Translate"
    component = "translate"
    rank = 10
    visual_gate = ("translate", "All")
    meanings: ClassVar[dict[str, str]] = {"All": "wins anywhere it fits"}

    def key(self, f: Translate) -> tuple[str, str]:
        return "translate", "All" if f.offset is None else f"{f.offset[0]},{f.offset[1]}"

    def moves_from(self, position: str) -> Moves:
        if position == "All":
            return MOVES
        d_row, d_col = (int(v) for v in position.split(","))
        return Moves(offsets=frozenset({(d_row, d_col)}))

    def asks_all(self, f: Translate) -> bool:
        return f.offset is None

    def moves(self, f: Translate) -> Moves:
        return MOVES

    def concrete(self, f: Translate) -> bool:
        return f.offset is not None

    def place(self, f: Translate, pattern: Pattern, rows: int, cols: int) -> Pattern | None:
        return pattern if f.offset is None else translate(pattern, f.offset, rows, cols)

    def generalising(self, base: Pattern, rows: int, cols: int) -> Translate | None:
        """Asked when the pattern can move, or can turn (a row that cannot turn where it
        stands may still turn once moved)."""
        moved = closure(base, MOVES, rows, cols)
        return TRANSLATE if len(moved) > 1 or turns_somewhere(base, rows, cols) else None

    def visual(self, state: LearnerState, rule: Rule) -> list[Translate]:
        spec = state.spec
        shifts = sorted(
            offsets(rule.base, spec.rows, spec.cols), key=lambda o: (abs(o[0]) + abs(o[1]), o)
        )
        return [Translate(offset=shift) for shift in shifts]

    def visual_effects(self, f: Translate, rule: int) -> tuple[Effect, ...]:
        return (Effect(rule, *self.key(f)), Effect(rule, "translate", "All", INDUCTION))

    def picture_effects(self, f: Translate, rule: int, free: frozenset[str]) -> tuple[Effect, ...]:
        return (Effect(rule, "translate", "All"),)

    def clause(self, spec: GameSpec, f: Translate, mine: str) -> str:
        if f.offset is None:
            return f"I move {mine} to any row and column where they fit"
        rows, cols = f.offset
        moves = [steps(rows, "row", "up", "down")] if rows else []
        moves += [steps(cols, "column", "to the right", "to the left")] if cols else []
        return f"I move {mine} {' and '.join(moves)}"

    def sentence(self, spec: GameSpec, f: Translate, mine: str, alone: bool) -> Sentence | None:
        if not alone or f.offset is not None:
            return None
        return Sentence(
            f"Do {mine} still win in any row and any column where they fit?",
            "Yes, anywhere they fit.",
            "No, not everywhere.",
            yes_means_win=True,
        )

    def meaning(self, position: str) -> str | None:
        return self.meanings.get(position, f"wins moved by {position} (rows, columns)")

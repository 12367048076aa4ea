"""Rotate (Table 2): the pattern turned about its pivot by an angle, or by every angle
that keeps it on the board (All)."""

from __future__ import annotations

from functools import lru_cache
from typing import ClassVar

from showme.schema.functions import ANGLES, Rotate
from showme.schema.game import GameSpec
from showme.service.kinds.base import INDUCTION, Effect, Kind
from showme.service.knowledge.extension import Moves, closure
from showme.service.knowledge.geometry import Pattern, rotate

ROTATE = Rotate()
MOVES = Moves(rotate_all=True)


@lru_cache(maxsize=1 << 12)
def turns_somewhere(base: Pattern, rows: int, cols: int) -> bool:
    """Whether the pattern turns on the board somewhere it can be moved to (a row that
    cannot turn where it stands may still turn once moved)."""
    moved = closure(base, Moves(translate_all=True), rows, cols)
    return any(rotate(m, a, rows, cols) for m in moved for a in ANGLES)


class RotateKind(Kind[Rotate]):
    name = "Rotate"
    component = "rotate"
    rank = 10
    meanings: ClassVar[dict[str, str]] = {"All": "wins turned to any angle that fits"}

    def key(self, f: Rotate) -> tuple[str, str]:
        return "rotate", "All" if f.angle is None else str(f.angle)

    def moves_from(self, position: str) -> Moves:
        return MOVES if position == "All" else Moves(angles=frozenset({int(position)}))

    def asks_all(self, f: Rotate) -> bool:
        return f.angle is None

    def moves(self, f: Rotate) -> Moves:
        return MOVES

    def concrete(self, f: Rotate) -> bool:
        return f.angle is not None

    def place(self, f: Rotate, pattern: Pattern, rows: int, cols: int) -> Pattern | None:
        return pattern if f.angle is None else rotate(pattern, f.angle, rows, cols)

    def generalising(self, base: Pattern, rows: int, cols: int) -> Rotate | None:
        """Asked when the pattern turns somewhere it can be moved to."""
        return ROTATE if turns_somewhere(base, rows, cols) else None

    def visual_effects(self, f: Rotate, rule: int) -> tuple[Effect, ...]:
        return (Effect(rule, *self.key(f)), Effect(rule, "rotate", "All", INDUCTION))

    def picture_effects(self, f: Rotate, rule: int, free: frozenset[str]) -> tuple[Effect, ...]:
        return (Effect(rule, "rotate", "All"),)

    def clause(self, spec: GameSpec, f: Rotate, mine: str) -> str:
        if f.angle is None:
            return f"I turn {mine} to every angle that fits on the board"
        way = "anticlockwise" if f.angle > 0 else "clockwise"
        return f"I turn {mine} {abs(f.angle)} degrees {way}"

    def joined(self, clause: str) -> str:
        return clause.replace("I turn", "turn")

    def how(self, base: Pattern, member: Pattern, rows: int, cols: int) -> str | None:
        for angle in ANGLES:
            if rotate(base, angle, rows, cols) == member:
                return f"Rotate({angle})"
        return None

    def meaning(self, position: str) -> str | None:
        return self.meanings.get(position, f"wins turned {position} degrees")

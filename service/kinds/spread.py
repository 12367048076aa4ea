"""Spread: the pattern's pieces anywhere along their own line, touching or not ("does
the gap matter?").

A ShiftBoard function the paper's tables lack, for rules that count rather than draw:
four of a player's discs anywhere in one column, with the other player's between them.
A line shown with a gap is a pattern like any other (its cells), and a believed "the gap
does not matter" closes it under every other choice of as many cells of its line, in
the same order (`geometry.spread`, `extension.closure`), so the belief changes what is
recognised; with "any column" also believed, every column.

Asked only of a straight line shown with a gap: a line shown touching is the paper's
(where "a longer line" and the rest are asked), so the paper's dialogs never hear it.
Its words ask whether the gap *matters*, so a plain "no" affirms that the boards, the
pieces spread along the line, still win (`Sentence.yes_means_win` is False).
"""

from __future__ import annotations

from typing import ClassVar

from showme.schema.functions import Spread
from showme.schema.game import GameSpec
from showme.service.kinds.base import Kind
from showme.service.kinds.words import Sentence
from showme.service.knowledge.extension import Moves
from showme.service.knowledge.geometry import Pattern, line_step, spread

SPREAD = Spread()
MOVES = Moves(spread=True)


def has_a_gap(base: Pattern, cols: int) -> bool:
    """A straight line whose cells do not all touch."""
    step = line_step(base, cols)
    if step is None:
        return False
    coords = sorted(divmod(cell, cols) for cell in base.cells)
    span = max(abs(coords[-1][0] - coords[0][0]), abs(coords[-1][1] - coords[0][1]))
    return span + 1 > len(coords)


class SpreadKind(Kind[Spread]):
    name = "Spread"
    component = "spread"
    rank = 10
    #: No expectation either way: counting rules are as likely as drawn ones.
    prior_from = "feature"
    meanings: ClassVar[dict[str, str]] = {"All": "wins with any gaps along its line"}

    def moves_from(self, position: str) -> Moves | None:
        return MOVES if position == "All" else None

    def asks_all(self, f: Spread) -> bool:
        return True

    def moves(self, f: Spread) -> Moves:
        return MOVES

    def generalising(self, base: Pattern, rows: int, cols: int) -> Spread | None:
        return SPREAD if has_a_gap(base, cols) else None

    def slot(self, f: Spread) -> str:
        return "translate"  # the learned policy's catalogue weighs it with the moves

    def clause(self, spec: GameSpec, f: Spread, mine: str) -> str:
        return f"I spread {mine} out along their line, with gaps anywhere"

    def joined(self, clause: str) -> str:
        return clause.replace("I spread", "spread")

    def sentence(self, spec: GameSpec, f: Spread, mine: str, alone: bool) -> Sentence | None:
        if not alone:
            return None
        return Sentence(
            f"Do the gaps between {mine} matter for this win?",
            "Yes, the gaps must stay as they are.",
            "No, anywhere along the line wins, touching or not.",
            yes_means_win=False,
        )

    def how(self, base: Pattern, member: Pattern, rows: int, cols: int) -> str | None:
        return "Spread()" if member in spread(base, rows, cols) else None

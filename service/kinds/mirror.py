"""Mirror: the pattern flipped over ("If I flip it over, do I still win?").

A ShiftBoard function the paper's tables lack: an L or an S and its mirror image are
different shapes that no turn or move makes of each other, so without it a variant where
only the S wins and one where the L wins in all eight forms look alike to the robot. The
reflection is in the column of the pivot (`geometry.mirror`): the pivot stays, as under
Rotate, and under gravity the flipped shape stands on the same supports. Its belief is
`mirror: All`, and a believed one closes the rule's pattern under flipping too
(`extension.closure`), so what is believed changes what is recognised and played.

It is asked only where it can tell something: when the demonstration's mirror image is
none of its quarter turns and moves (a straight line and a square are their own mirror
image up to a turn, so it is never asked of them), and when the flipped shape fits on the
board where the question shows it (`actions`: a question that shows nothing new is not
asked).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar

from showme.schema.functions import ANGLES, Mirror
from showme.schema.game import GameSpec
from showme.service.kinds.base import Kind
from showme.service.knowledge.extension import Moves, flips_to_new_shape
from showme.service.knowledge.geometry import Pattern, mirror, rotate

if TYPE_CHECKING:
    from showme.service.knowledge.learner import LearnerState
    from showme.service.knowledge.rules import Rule

MIRROR = Mirror()
MOVES = Moves(mirror=True)


class MirrorKind(Kind[Mirror]):
    name = "Mirror"
    component = "mirror"
    rank = 10
    #: Visual, it is one board: the demonstration flipped over where it stands.
    pictured = True
    visual_gate = ("mirror", "All")
    picture = MIRROR
    #: The robot expects a flip to win as often as a turn (the game files name no prior).
    prior_from = "rotate"
    meanings: ClassVar[dict[str, str]] = {"All": "wins flipped over (its mirror image)"}

    def moves_from(self, position: str) -> Moves | None:
        return MOVES if position == "All" else None

    def asks_all(self, f: Mirror) -> bool:
        return True

    def moves(self, f: Mirror) -> Moves:
        return MOVES

    def place(self, f: Mirror, pattern: Pattern, rows: int, cols: int) -> Pattern | None:
        return mirror(pattern, rows, cols)

    def generalising(self, base: Pattern, rows: int, cols: int) -> Mirror | None:
        return MIRROR if flips_to_new_shape(base.cells, base.pivot, cols) else None

    def visual(self, state: LearnerState, rule: Rule) -> list[Mirror]:
        return [MIRROR]

    def slot(self, f: Mirror) -> str:
        return "rotate"  # the learned policy's catalogue weighs a flip with the turns

    def clause(self, spec: GameSpec, f: Mirror, mine: str) -> str:
        return f"I flip {mine} over"

    def joined(self, clause: str) -> str:
        return clause.replace("I flip", "flip")

    def how(self, base: Pattern, member: Pattern, rows: int, cols: int) -> str | None:
        flipped = mirror(base, rows, cols)
        if flipped is None:
            return None
        if flipped == member:
            return "Mirror()"
        for angle in ANGLES:
            if rotate(flipped, angle, rows, cols) == member:
                return f"Mirror() Rotate({angle})"
        return None

"""AddPiece (Table 4): one of the other player's pieces added, at a cell or anywhere."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, ClassVar

from showme.schema.acts import Claim
from showme.schema.board import Board
from showme.schema.functions import AddPiece, Function
from showme.schema.game import GameSpec
from showme.service.kinds.base import Group, Kind
from showme.service.knowledge.geometry import Pattern
from showme.service.knowledge.variations import additions

if TYPE_CHECKING:
    from showme.service.knowledge.learner import LearnerState
    from showme.service.knowledge.rules import Rule

#: Anywhere: the one Table 5 joins with a ShiftBoard function.
ANYWHERE = AddPiece()


class AddPieceKind(Kind[AddPiece]):
    name = "AddPiece"
    component = "other_player"
    adds_other_piece = True
    visual_gate = ("other_player", "no_effect")
    meanings: ClassVar[dict[str, str]] = {
        "no_effect": "the other player's pieces elsewhere do not spoil it"
    }

    def key(self, f: AddPiece) -> tuple[str, str]:
        return "other_player", "no_effect"

    def change(
        self,
        f: AddPiece,
        spec: GameSpec,
        patterns: Sequence[Pattern],
        boards: list[Board],
        claim: Claim,
        player: int,
        visual: bool,
    ) -> tuple[list[Board], Claim]:
        return [a for b in boards for a in additions(spec, b, player, f.position)], claim

    def added(self, f: AddPiece, spec: GameSpec, board: Board, player: int) -> list[Board]:
        return additions(spec, board, player, f.position)

    def verbal(self, state: LearnerState, rule: Rule, shifts: Sequence[Function]) -> list[Group]:
        return []  # asked with a shift (`actions`) or as `RequestOtherPlayer`

    def visual(self, state: LearnerState, rule: Rule) -> list[AddPiece]:
        return [AddPiece(position=cell) for cell in range(state.spec.cells)]

    def slot(self, f: AddPiece) -> str:
        return "other_player"

    def clause(self, spec: GameSpec, f: AddPiece, mine: str) -> str:
        where = "anywhere" if f.position is None else f"on cell {f.position}"
        if spec.owner_feature is None:  # shared pieces: nobody's own
            return f"another piece is added {where}"
        return f"one of the other player's {spec.piece_word}s is added {where}"

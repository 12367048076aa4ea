"""The functions of Tables 2-4, as data with the paper's formal rendering.

`Translate(offset=None)` and `Rotate(angle=None)` mean "All": every valid offset or
angle. Angles are multiples of 45 degrees, positive counter-clockwise (row up, column
right), so a vertical line turned by 45 leans up-left: the anti-diagonal. The paper's
Table 1 prints "125" where 135 is meant.

Families: ShiftBoard functions (Permute, Translate, Rotate, and two the paper's tables
lack: Mirror, the mirror image, and Spread, the gaps along a line) re-arrange the pieces,
ChangeDisk functions (AddPiece, RemovePiece) change how many there are, and WinProperty
asks about a feature. Table 5
builds questions from at most one of each of the first two.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field

ANGLES = (45, 90, 135, 180, -45, -90, -135)


class _Function(BaseModel):
    model_config = ConfigDict(frozen=True)


class Permute(_Function):
    kind: Literal["Permute"] = "Permute"
    family: Literal["shift"] = "shift"

    def formal(self) -> str:
        return "Permute()"


class Translate(_Function):
    kind: Literal["Translate"] = "Translate"
    family: Literal["shift"] = "shift"
    offset: tuple[int, int] | None = None  # (rows, columns); None: All

    def formal(self) -> str:
        return "Translate(All)" if self.offset is None else f"Translate(offset={self.offset})"


class Rotate(_Function):
    kind: Literal["Rotate"] = "Rotate"
    family: Literal["shift"] = "shift"
    angle: int | None = None  # degrees, counter-clockwise; None: All

    def formal(self) -> str:
        return "Rotate(All)" if self.angle is None else f"Rotate(angle={self.angle})"


class Mirror(_Function):
    """The pattern flipped over: its mirror image, reflected in the column of its pivot
    (the pivot stays, as under Rotate). Asked of a shape whose mirror image is none of
    its turns (an L, an S): "If I flip it over, do I still win?"."""

    kind: Literal["Mirror"] = "Mirror"
    family: Literal["shift"] = "shift"

    def formal(self) -> str:
        return "Mirror()"


class Spread(_Function):
    """The pattern's pieces anywhere along their own straight line, in the same order,
    touching or not: "does the gap matter?", asked of a line shown with a gap (four discs
    in one column with another piece between them)."""

    kind: Literal["Spread"] = "Spread"
    family: Literal["shift"] = "shift"

    def formal(self) -> str:
        return "Spread()"


class AddPiece(_Function):
    """Add a piece; `piece="other"` means one of the other player's, `position=None` anywhere."""

    kind: Literal["AddPiece"] = "AddPiece"
    family: Literal["change"] = "change"
    position: int | None = None
    piece: str = "other"

    def formal(self) -> str:
        where = "Any" if self.position is None else str(self.position)
        return f"AddPiece(position={where}, feature={self.piece})"


class RemovePiece(_Function):
    kind: Literal["RemovePiece"] = "RemovePiece"
    family: Literal["change"] = "change"
    position: int | None = None  # None: any one of the pattern's pieces

    def formal(self) -> str:
        where = "Any" if self.position is None else str(self.position)
        return f"RemovePiece(position={where})"


class ReplacePieces(_Function):
    """Every piece swapped for one whose `feature` takes another value, the same for all:
    RemovePiece then AddPiece at each position (Table 4), asked as one change."""

    kind: Literal["ReplacePieces"] = "ReplacePieces"
    family: Literal["change"] = "change"
    feature: str

    def formal(self) -> str:
        return f"ReplacePieces(feature={self.feature})"


class WinProperty(_Function):
    kind: Literal["WinProperty"] = "WinProperty"
    family: Literal["property"] = "property"
    feature: str

    def formal(self) -> str:
        return f"WinProperty({self.feature})"


Function = Annotated[
    Permute
    | Translate
    | Rotate
    | Mirror
    | Spread
    | AddPiece
    | RemovePiece
    | ReplacePieces
    | WinProperty,
    Field(discriminator="kind"),
]

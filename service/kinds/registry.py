"""The one table of question kinds, keyed by the schema's `kind`, in the order the
ShiftBoard functions are joined into compound questions (Permute, Translate, Rotate,
Mirror, Spread)."""

from __future__ import annotations

from typing import Any

from showme.schema.functions import Function
from showme.service.kinds.add_piece import AddPieceKind
from showme.service.kinds.base import Kind
from showme.service.kinds.mirror import MirrorKind
from showme.service.kinds.permute import PermuteKind
from showme.service.kinds.remove_piece import RemovePieceKind
from showme.service.kinds.replace_pieces import ReplacePiecesKind
from showme.service.kinds.rotate import RotateKind
from showme.service.kinds.spread import SpreadKind
from showme.service.kinds.translate import TranslateKind
from showme.service.kinds.win_property import WinPropertyKind

KINDS: dict[str, Kind[Any]] = {
    kind.name: kind
    for kind in (
        PermuteKind(),
        TranslateKind(),
        RotateKind(),
        MirrorKind(),
        SpreadKind(),
        RemovePieceKind(),
        AddPieceKind(),
        ReplacePiecesKind(),
        WinPropertyKind(),
    )
}


def kind_of(f: Function) -> Kind[Any]:
    """The kind of a function: what every dispatch site asks it through."""
    return KINDS[f.kind]


def kinds() -> tuple[Kind[Any], ...]:
    """Every kind, in the table's order."""
    return tuple(KINDS.values())


def meaning(component: str, position: str) -> str | None:
    """A believed position in words, as the kind of its component says it."""
    for kind in KINDS.values():
        if kind.component == component and (words := kind.meaning(position)) is not None:
            return words
    return None


def prior_family(component: str) -> str | None:
    """The priors' family a component's expectation is read from, where its kind says."""
    for kind in KINDS.values():
        if kind.component == component and kind.prior_from is not None:
            return kind.prior_from
    return None

"""Whether a question shows anything: its boards built one at a time, up to the first.

The `best` policy asks of every candidate question whether its boards exist and are not
just the demonstration itself, and most candidates are never asked: building all of
their boards (a filler search each, for a position of play) only to see whether there
is one cost most of a turn. Here the candidates of `denotation` are realized lazily, in
the same order, and the search stops at the first board that answers; the full
denotation is built only for the question asked. The answer is exactly what the full
denotation would give (a regression log replays unchanged).
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from functools import lru_cache
from itertools import chain

from showme.schema.acts import RequestInfo
from showme.schema.board import Board
from showme.schema.functions import (
    AddPiece,
    Permute,
    RemovePiece,
    Rotate,
    Translate,
    WinProperty,
)
from showme.schema.game import GameSpec, game_spec
from showme.service.knowledge.denotation import (
    denote,
    each_shifted,
    free_features_of,
    held_moves,
    lengthened,
    rearranged,
    reduced,
    replaced,
    reshared,
    varied,
)
from showme.service.knowledge.extension import Moves
from showme.service.knowledge.geometry import Pattern, Placement
from showme.service.knowledge.learner import LearnerState
from showme.service.knowledge.realize import realize


def _realized(
    spec: GameSpec,
    candidates: Iterable[Sequence[Placement]],
    spare: int = 0,
    like: Pattern | None = None,
) -> Iterator[Board]:
    for pieces in candidates:
        board = realize(spec, pieces, spare, like)
        if board is not None:
            yield board


def _any_other(boards: Iterator[Board], shown: Board | None) -> bool:
    return any(board != shown for board in boards)


def _property_shows(
    spec: GameSpec, base: Pattern, free: frozenset[str], feature: str, shown: Board | None
) -> bool:
    """As `denotation._property`, up to the first board other than `shown`."""
    if feature == "longer":
        if spec.owner_feature is None:
            return False
        for group in lengthened(spec, base):
            boards = _realized(spec, group, like=base)
            first = next(boards, None)
            if first is not None:  # the denotation is this group's boards
                return first != shown or _any_other(boards, shown)
        return False
    candidates: Iterable[Sequence[Placement]]
    if feature == "as_before":
        candidates = chain.from_iterable(
            varied(spec, base, frozenset(), name) for name in sorted(free)
        )
    elif feature == "shared":
        candidates = reshared(spec, base, free)
    elif feature == "quantity":
        candidates = reduced(base)
    elif feature == "pattern":
        candidates = rearranged(spec, base)
    else:
        candidates = varied(spec, base, free, feature)
    return _any_other(_realized(spec, candidates, like=base), shown)


@lru_cache(maxsize=1 << 14)
def _shows(
    game: str,
    base: Pattern,
    free: frozenset[str],
    act: RequestInfo,
    held: Moves,
    other_than_base: bool,
) -> bool:
    spec = game_spec(game)
    shown = realize(spec, base.pieces) if other_than_base else None
    for f in act.functions:
        if isinstance(f, WinProperty):
            return _property_shows(spec, base, free, f.feature, shown)
        if f.kind == "ReplacePieces":
            return _any_other(_realized(spec, replaced(spec, base, f.feature)), shown)
    shifts = [f for f in act.functions if isinstance(f, Translate | Rotate | Permute)]
    patterns = each_shifted(spec, base, shifts, held)
    removals = [f for f in act.functions if isinstance(f, RemovePiece)]
    if removals:
        position = removals[-1].position
        candidates = (r for p in patterns for r in reduced(p, position))
        return _any_other(_realized(spec, candidates, like=base), shown)
    return _any_other(_realized(spec, (sorted(p.pieces) for p in patterns)), shown)


def shows_a_board(state: LearnerState, act: RequestInfo, *, other_than_base: bool) -> bool:
    """Whether `denote(state, act)` has a board (one other than the rule's base board,
    realized as it stands, when `other_than_base`)."""
    rule = state.rule(act.rule)
    if any(isinstance(f, AddPiece) for f in act.functions):
        boards = denote(state, act)[0]  # additions: not walked lazily, built in full
        only_base = len(boards) == 1 and boards[0] == realize(state.spec, rule.base.pieces)
        return bool(boards) and (not only_base or not other_than_base)
    free = free_features_of(state, act)
    return _shows(state.game, rule.base, free, act, held_moves(rule, act), other_than_base)

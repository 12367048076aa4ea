"""Whether a question shows anything: its boards built one at a time, up to the first.

The `best` policy asks of every candidate question whether its boards exist and are not
just the demonstration itself, and most candidates are never asked: building all of
their boards (a filler search each, for a position of play) only to see whether there
is one cost most of a turn. Here the candidates of `denotation` are realized lazily, in
the same order (each kind's `own_shows` and `lazy_change` as its `own_denotation` and
`change`), and the search stops at the first board that answers; the full denotation is
built only for the question asked. The answer is exactly what the full denotation would
give (a regression log replays unchanged).
"""

from __future__ import annotations

from functools import lru_cache

from showme.schema.acts import RequestInfo
from showme.schema.game import game_spec
from showme.service.kinds.registry import kind_of
from showme.service.knowledge.denotation import (
    denote,
    each_shifted,
    free_features_of,
    held_moves,
)
from showme.service.knowledge.extension import Moves
from showme.service.knowledge.geometry import Pattern
from showme.service.knowledge.learner import LearnerState
from showme.service.knowledge.realize import realize
from showme.service.knowledge.variations import any_other, realized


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
        own = kind_of(f).own_shows(f, spec, base, free, shown)
        if own is not None:
            return own
    shifts = [f for f in act.functions if f.family == "shift"]
    patterns = each_shifted(spec, base, shifts, held)
    changes = [
        change for f in act.functions if (change := kind_of(f).lazy_change(f, patterns)) is not None
    ]
    if changes:
        return any_other(realized(spec, changes[-1], like=base), shown)
    return any_other(realized(spec, (sorted(p.pieces) for p in patterns)), shown)


def shows_a_board(state: LearnerState, act: RequestInfo, *, other_than_base: bool) -> bool:
    """Whether `denote(state, act)` has a board (one other than the rule's base board,
    realized as it stands, when `other_than_base`)."""
    rule = state.rule(act.rule)
    if any(kind_of(f).adds_other_piece for f in act.functions):
        boards = denote(state, act)[0]  # additions: not walked lazily, built in full
        only_base = len(boards) == 1 and boards[0] == realize(state.spec, rule.base.pieces)
        return bool(boards) and (not only_base or not other_than_base)
    free = free_features_of(state, act)
    return _shows(state.game, rule.base, free, act, held_moves(rule, act), other_than_base)

"""The boards a question's functions make of a pattern: the variations every kind builds from.

A question kind (`service/kinds/`) says which of these its functions make; they are here,
below both the kinds and `denotation`, so that a kind reads them without reading the
dispatch that calls it. Every board is physically valid for its game (`realize`); a
variation that cannot stand on the table is never shown.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from functools import lru_cache
from itertools import combinations, product

from showme.schema.acts import Claim
from showme.schema.board import Board
from showme.schema.game import GameSpec, spec_key, spec_of
from showme.service.knowledge.extension import Moves, closure, flips_to_new_shape
from showme.service.knowledge.geometry import Pattern, Placement, continuation
from showme.service.knowledge.realize import realize, stack_onto

Denotation = tuple[tuple[Board, ...], Claim]
#: What keeps a shape the same shape: moved, turned, flipped over (a rearrangement that is
#: only the mirror image asks nothing about the shape: the mirror image is asked itself).
#: Flipping is left out where it makes nothing new (a line): the closure of `TURNED` is
#: then the same, and one the rules' own beliefs have already built.
CONGRUENT = Moves(translate_all=True, rotate_all=True, mirror=True)
TURNED = Moves(translate_all=True, rotate_all=True)


def other_pieces(spec: GameSpec, board: Board, player: int) -> list[str]:
    """Pieces the other side could add: the opponent's, or any unused piece in Quarto."""
    used = board.piece_count()
    if spec.owner_feature is None:
        return [code for code, n in spec.supply if used[code] < n]
    owner = spec.opponent(player).owns or ""
    index = spec.feature_index(spec.owner_feature)
    return [code for code, n in spec.supply if code[index] == owner and used[code] < n]


def additions(spec: GameSpec, board: Board, player: int, cell: int | None = None) -> list[Board]:
    cells = range(spec.cells) if cell is None else [cell]
    codes = other_pieces(spec, board, player)
    found = []
    for target in cells:
        if board.cells[target]:
            continue  # elsewhere: a win once made is not covered over
        for code in codes:
            added = stack_onto(spec, board, target, code)
            if added is not None:
                found.append(added)
    return found


def reduced(base: Pattern, position: int | None = None) -> list[list[Placement]]:
    pieces = sorted(base.pieces)
    return [[p for p in pieces if p[0] != cell] for cell, _ in pieces if position in (None, cell)]


def _neighbourhood(spec: GameSpec, cells: set[int]) -> set[int]:
    found = set()
    for cell in cells:
        row, col = divmod(cell, spec.cols)
        for d_row in (-1, 0, 1):
            for d_col in (-1, 0, 1):
                r, c = row + d_row, col + d_col
                if 0 <= r < spec.rows and 0 <= c < spec.cols:
                    found.add(r * spec.cols + c)
    return found


def rearranged(spec: GameSpec, base: Pattern) -> tuple[tuple[Placement, ...], ...]:
    """The same pieces with one moved next to the others, into a shape no rotation or shift
    makes: the smallest change that keeps the count and breaks the shape. Asked of a new
    rule by both the search for a board and the question, so kept per base."""
    return _rearranged(spec_key(spec), base)


@lru_cache(maxsize=1 << 12)
def _cell_sets(members: frozenset[Pattern]) -> frozenset[tuple[int, ...]]:
    return frozenset(m.cells for m in members)


@lru_cache(maxsize=1 << 12)
def _rearranged(game: str | GameSpec, base: Pattern) -> tuple[tuple[Placement, ...], ...]:
    spec = spec_of(game)
    same = CONGRUENT if flips_to_new_shape(base.cells, base.pivot, spec.cols) else TURNED
    congruent = _cell_sets(closure(base, same, spec.rows, spec.cols))
    pieces = sorted(base.pieces)
    occupied = {cell for cell, _ in pieces}
    near = sorted(_neighbourhood(spec, occupied) - occupied)
    found = []
    for moved_cell, code in pieces:
        for target in near:
            candidate = [p for p in pieces if p[0] != moved_cell] + [(target, code)]
            if tuple(sorted(c for c, _ in candidate)) not in congruent:
                found.append(tuple(candidate))
    return tuple(found)


def varied(
    spec: GameSpec, base: Pattern, free: frozenset[str], feature: str
) -> list[list[Placement]]:
    """The pattern with `feature` (and every feature already believed free) changed: at one
    cell at a time, and at all cells alike. Judging single-cell changes is what tells a
    shared feature from a coincidence."""
    names = sorted({feature} | free)
    indices = [spec.feature_index(n) for n in names]
    combos = list(product(*(spec.feature(n).values for n in names)))
    pieces = sorted(base.pieces)

    def with_values(code: str, values: tuple[str, ...]) -> str:
        chars = list(code)
        for index, value in zip(indices, values, strict=True):
            chars[index] = value
        return "".join(chars)

    found = []
    for at, (cell, code) in enumerate(pieces):
        for values in combos:
            changed = with_values(code, values)
            if changed != code:
                found.append([*pieces[:at], (cell, changed), *pieces[at + 1 :]])
    for values in combos:
        found.append([(cell, with_values(code, values)) for cell, code in pieces])
    return found


def replaced(spec: GameSpec, base: Pattern, feature: str) -> list[list[Placement]]:
    """The pattern with every piece's `feature` set to each other shared value."""
    index = spec.feature_index(feature)
    pieces = sorted(base.pieces)
    current = {code[index] for _, code in pieces}
    return [
        [(cell, code[:index] + value + code[index + 1 :]) for cell, code in pieces]
        for value in spec.feature(feature).values
        if {value} != current
    ]


def boards_of(
    spec: GameSpec,
    candidates: Iterable[Sequence[Placement]],
    spare: int = 0,
    like: Pattern | None = None,
) -> list[Board]:
    """The distinct legal boards showing these candidates, in order (`spare`: pieces of
    the other player the question adds to each; `like`: the rule's pattern when the
    candidates change it, whose shape no filler may copy, `realize`)."""
    boards: dict[Board, None] = {}
    for pieces in candidates:
        board = realize(spec, pieces, spare, like)
        if board is not None:
            boards.setdefault(board)
    return list(boards)


def realized(
    spec: GameSpec,
    candidates: Iterable[Sequence[Placement]],
    spare: int = 0,
    like: Pattern | None = None,
) -> Iterator[Board]:
    """`boards_of` one at a time (repeats included): a search for a question's first
    board (`showing`) stops at the first that answers."""
    for pieces in candidates:
        board = realize(spec, pieces, spare, like)
        if board is not None:
            yield board


def any_other(boards: Iterator[Board], shown: Board | None) -> bool:
    return any(board != shown for board in boards)


def lengthened(spec: GameSpec, base: Pattern) -> tuple[tuple[tuple[Placement, ...], ...], ...]:
    """The line made one longer at either end with one more of the player's pieces, for
    every place it may stand, lowest first (under gravity the fewest supports to fill):
    a line reaching the edge at both ends is shown moved (an anti-diagonal corner to
    corner), and a place whose board cannot be set up gives way to the next. Kept per
    base, as `rearranged`."""
    return _lengthened(spec_key(spec), base)


@lru_cache(maxsize=1 << 12)
def _lengthened(
    game: str | GameSpec, base: Pattern
) -> tuple[tuple[tuple[Placement, ...], ...], ...]:
    spec = spec_of(game)
    moved = closure(base, Moves(translate_all=True), spec.rows, spec.cols)

    def height(member: Pattern) -> int:
        return sum(cell // spec.cols for cell in member.cells) if spec.gravity else 0

    def order(m: Pattern) -> tuple[int, bool, int, tuple[Placement, ...]]:
        return height(m), m != base, abs(m.pivot - base.pivot), m.key()

    options = []
    for member in sorted(moved, key=order):
        ends = continuation(member, spec.rows, spec.cols)
        if ends:
            pieces = sorted(member.pieces)
            options.append(tuple((*pieces, (end, pieces[0][1])) for end in ends))
    return tuple(options)


def reshared(spec: GameSpec, base: Pattern, free: frozenset[str]) -> list[list[Placement]]:
    """The pattern's cells holding pieces that share one value of another feature and
    nothing else: what "does that go for every feature?" shows, one board per value."""
    kept = [f.name for f in spec.piece_features() if f.name not in free]
    cells = sorted(base.cells)
    codes = [code for code, _ in spec.supply]
    found = []
    for feature in spec.piece_features():
        if feature.name in kept:
            continue
        index = spec.feature_index(feature.name)
        for value in feature.values:
            options = [c for c in codes if c[index] == value]
            for combo in combinations(options, len(cells)):
                shared = [i for i in range(len(spec.features)) if len({c[i] for c in combo}) == 1]
                if shared == [index]:
                    found.append(list(zip(cells, combo, strict=True)))
                    break
    return found

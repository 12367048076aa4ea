"""The true win rules, evaluated: the game file's `rules` table (see `true_rules`) applied
to boards, and the true minimal win patterns it implies for scoring. They live here, with
the simulated teacher, and nowhere in the service; nothing here comes from the learner.

A true minimal win pattern is written like a recognised one: (cell, code) constraints with
`*` for any value of a feature; a code written `~code` says that the piece seen at that
cell must not match `code` (an empty cell never does). Gomoku's "exactly five" is the
five cells plus `~` constraints on the two cells that would make the line longer.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from functools import cache, lru_cache
from itertools import combinations

from showme.clients.simulated.true_rules import STEPS, WinShape, true_rules
from showme.schema.acts import Claim
from showme.schema.board import Board
from showme.schema.game import WILDCARD, GameSpec, spec_key, spec_of

Pattern = tuple[tuple[int, str], ...]
NOT = "~"


@dataclass(frozen=True)
class Place:
    """Where one way to win can be made: its cells and, for a line, the cell just before
    and just after it along its direction (None off the board)."""

    cells: tuple[int, ...]
    ends: tuple[int | None, int | None] = (None, None)


def _cell(rows: int, cols: int, row: int, col: int) -> int | None:
    return row * cols + col if 0 <= row < rows and 0 <= col < cols else None


@cache
def places(rows: int, cols: int, win: WinShape) -> tuple[Place, ...]:
    """Every placement of one way to win on a `rows` x `cols` board, each once."""
    if win.shape == "cells":
        return _form_places(rows, cols, win)
    if win.shape == "count":
        return _count_places(rows, cols, win)
    found: list[Place] = []
    for row in range(rows):
        for col in range(cols):
            if win.shape == "square":
                side = range(win.length or 0)
                block = [_cell(rows, cols, row + r, col + c) for r in side for c in side]
                if all(b is not None for b in block):
                    found.append(Place(tuple(sorted(b for b in block if b is not None))))
                continue
            for direction in win.directions:
                d_row, d_col = STEPS[direction]
                length = win.length or 0
                run = [_cell(rows, cols, row + i * d_row, col + i * d_col) for i in range(length)]
                if any(c is None for c in run):
                    continue
                before = _cell(rows, cols, row - d_row, col - d_col)
                after = _cell(rows, cols, row + length * d_row, col + length * d_col)
                cells = tuple(sorted(c for c in run if c is not None))
                found.append(Place(cells, (before, after)))
    return tuple(sorted(set(found), key=lambda p: p.cells))


def _form_places(rows: int, cols: int, win: WinShape) -> tuple[Place, ...]:
    """A shape of cells in each orientation it wins in, at every translation that keeps
    it on the board."""
    found: set[tuple[int, ...]] = set()
    for form in win.forms():
        height = max(r for r, _ in form) + 1
        width = max(c for _, c in form) + 1
        for row in range(rows - height + 1):
            for col in range(cols - width + 1):
                found.add(tuple(sorted((row + r) * cols + col + c for r, c in form)))
    return tuple(Place(cells) for cells in sorted(found))


def _count_places(rows: int, cols: int, win: WinShape) -> tuple[Place, ...]:
    """Any `length` cells of one whole row, column or diagonal (of the rule's
    directions), touching or not."""
    found: set[tuple[int, ...]] = set()
    for direction in win.directions:
        d_row, d_col = STEPS[direction]
        for row in range(rows):
            for col in range(cols):
                if _cell(rows, cols, row - d_row, col - d_col) is not None:
                    continue  # not where a whole line of the board starts
                line = []
                r, c = row, col
                while (cell := _cell(rows, cols, r, c)) is not None:
                    line.append(cell)
                    r, c = r + d_row, c + d_col
                found.update(combinations(line, win.length or 0))
    return tuple(Place(cells) for cells in sorted(found))


def game_places(spec: GameSpec) -> tuple[tuple[WinShape, Place], ...]:
    """Every place of every way to win, kept per game by its name (`spec_key`): the judge
    asks for them on every board, and a `GameSpec` hashes every nested field per lookup."""
    return _game_places(spec_key(spec))


@cache
def _game_places(game: str | GameSpec) -> tuple[tuple[WinShape, Place], ...]:
    spec = spec_of(game)
    return tuple((w, p) for w in true_rules(spec).wins for p in places(spec.rows, spec.cols, w))


@cache
def _covering_any(game: str | GameSpec) -> bool:
    spec = spec_of(game)
    return true_rules(spec).covering == "any"


def game_lines(spec: GameSpec) -> tuple[tuple[int, ...], ...]:
    """The cells of every way to win, once each."""
    return tuple(sorted({p.cells for _, p in game_places(spec)}))


def _holdings(spec: GameSpec, board: Board) -> dict[str, int]:
    """The cells where a piece of each owner counts, as bitmasks (bit `cell`), in one pass
    over the board: the top piece, or any piece of the stack with covering = "any"."""
    index = spec.feature_index(spec.owner_feature or "")
    held: dict[str, int] = {}
    if _covering_any(spec_key(spec)):
        for cell, stack in enumerate(board.cells):
            for piece in stack:
                held[piece[index]] = held.get(piece[index], 0) | 1 << cell
        return held
    for cell, stack in enumerate(board.cells):
        if stack:
            owner = stack[-1][index]
            held[owner] = held.get(owner, 0) | 1 << cell
    return held


@dataclass(frozen=True, slots=True)
class _Mask:
    """A place of one player's pieces as bitmasks: its cells, and the ends on the board."""

    cells: tuple[int, ...]
    mask: int
    ends: int
    both_ends: bool  # neither end is off the board
    exact: bool
    blocked: bool


@cache
def _owner_masks(game: str | GameSpec) -> tuple[_Mask, ...]:
    spec = spec_of(game)
    found = []
    for win, place in game_places(spec):
        ends = [e for e in place.ends if e is not None]
        found.append(
            _Mask(
                cells=place.cells,
                mask=sum(1 << c for c in place.cells),
                ends=sum(1 << e for e in ends),
                both_ends=len(ends) == len(place.ends),
                exact=win.exact,
                blocked=win.blocked,
            )
        )
    return tuple(found)


def _share_indices(spec: GameSpec, win: WinShape) -> tuple[int, ...]:
    """The code positions of the features whose sharing makes this win."""
    names = win.features or tuple(f.name for f in spec.piece_features())
    return tuple(spec.feature_index(n) for n in names)


def _feature_lines(
    spec: GameSpec, board: Board, places: Iterable[tuple[WinShape, Place]]
) -> set[tuple[int, ...]]:
    """Every place of `places` full of pieces that share a winning feature (shared
    pieces, Quarto). The judge of every question asks this of every place on every
    board, so the positions of each win's features are worked out once per call, not
    once per place."""
    cells = board.cells
    indices: dict[int, tuple[int, ...]] = {}
    found = set()
    for win, place in places:
        tops = []
        for cell in place.cells:
            stack = cells[cell]
            if not stack:
                break
            tops.append(stack[-1])
        else:
            shared = indices.get(id(win))
            if shared is None:
                shared = indices[id(win)] = _share_indices(spec, win)
            if any(len({top[i] for top in tops}) == 1 for i in shared):
                found.add(place.cells)
    return found


def winning_lines(spec: GameSpec, board: Board, player: int) -> tuple[tuple[int, ...], ...]:
    """The cells of every win `player` has on `board`, by the true rules: every place all
    `player`'s, not lengthened by more of theirs (exact), not closed by the other's at both
    ends (blocked). Kept per board, the game by its name (`spec_key`)."""
    return _winning_lines(spec_key(spec), board, player)


@lru_cache(maxsize=1 << 18)
def _winning_lines(game: str | GameSpec, board: Board, player: int) -> tuple[tuple[int, ...], ...]:
    spec = spec_of(game)
    found: set[tuple[int, ...]] = set()
    if spec.owner_feature is None:
        return tuple(sorted(_feature_lines(spec, board, game_places(spec))))
    held = _holdings(spec, board)
    own, other = _owners(game, player)
    mine, theirs = held.get(own, 0), held.get(other, 0)
    for place in _owner_masks(game):  # `_wins`, written out: boards by the ten thousand
        if mine & place.mask != place.mask or (place.exact and mine & place.ends):
            continue
        if not (place.blocked and place.both_ends and theirs & place.ends == place.ends):
            found.add(place.cells)
    return tuple(sorted(found))


def _wins_at(places: _Through, mine: int, theirs: int) -> bool:
    """Whether any of `places` wins (`_wins`): the plain ones as bare masks first."""
    for mask in places.plain:
        if mine & mask == mask:
            return True
    return any(_wins(place, mine, theirs) for place in places.other)


def _wins(place: _Mask, mine: int, theirs: int) -> bool:
    """The place is all mine, not lengthened by another of mine (exact), not closed at
    both ends by theirs (blocked)."""
    if mine & place.mask != place.mask:
        return False
    if place.exact and mine & place.ends:
        return False
    return not (place.blocked and place.both_ends and theirs & place.ends == place.ends)


def held_cells(spec: GameSpec, board: Board) -> dict[str, int]:
    """What each player's pieces hold on `board` (`_holdings`), by what the player owns:
    the `held` that `somebody_wins_through` reads."""
    held = _holdings(spec, board)
    return {p.owns or "": held.get(p.owns or "", 0) for p in spec.players}


def somebody_wins_through(spec: GameSpec, cell: int, held: dict[str, int]) -> bool:
    """Whether either player wins at a place that holds `cell` (a game of players'
    pieces), `held` being `held_cells` of the board: after one piece goes on an empty
    cell, the only places whose verdict can turn to a win (the others are as they were,
    or lengthened or closed by that piece, which wins nothing)."""
    game = spec_key(spec)
    places = _masks_through(game)[cell]
    return any(
        _wins_at(places, held.get(own, 0), held.get(other, 0)) for _, own, other in _sides(game)[1]
    )


def _wins_through(
    game: str | GameSpec, board: Board, player: int, cell: int, held: dict[str, int]
) -> bool:
    """Whether `player` wins at a place through `cell` (`_winning_lines` on those places
    alone), `held` the cells each owner holds (`held_cells`); not kept: the boards of a game
    in play are asked once."""
    spec = spec_of(game)
    if spec.owner_feature is None:
        return bool(_feature_lines(spec, board, _places_through(game)[cell]))
    for side, own, other in _sides(game)[1]:
        if side == player:
            mine, theirs = held.get(own, 0), held.get(other, 0)
            return _wins_at(_masks_through(game)[cell], mine, theirs)
    raise KeyError(player)


@cache
def _places_through(game: str | GameSpec) -> tuple[tuple[tuple[WinShape, Place], ...], ...]:
    """Per cell, the places of every way to win that hold it."""
    spec = spec_of(game)
    places = game_places(spec)
    return tuple(tuple(wp for wp in places if cell in wp[1].cells) for cell in range(spec.cells))


@dataclass(frozen=True, slots=True)
class _Through:
    """The places through one cell: `plain` ones (neither exact nor blocked), a win when
    all theirs, as bare masks; the `other` ones to be read in full (`_wins`)."""

    plain: tuple[int, ...]
    other: tuple[_Mask, ...]


@cache
def _masks_through(game: str | GameSpec) -> tuple[_Through, ...]:
    """Per cell, the places of one player's pieces that hold it."""
    spec = spec_of(game)
    masks = _owner_masks(game)
    found = []
    for cell in range(spec.cells):
        here = [m for m in masks if m.mask >> cell & 1]
        plain = tuple(m.mask for m in here if not m.exact and not m.blocked)
        found.append(_Through(plain, tuple(m for m in here if m.exact or m.blocked)))
    return tuple(found)


def is_win(spec: GameSpec, board: Board, player: int) -> bool:
    return bool(winning_lines(spec, board, player))


def sequence_holds(spec: GameSpec, moves: Iterable[tuple[int, str]], player: int) -> bool:
    """A game played move by move reaches a win for `player` at its last move, and no
    win for anybody before it. Kept per game (`spec_key`), moves and player: the same
    games of a pattern are judged session after session. A question's games come as
    tuples of tuples already (validated): those are the key as they are."""
    if not isinstance(moves, tuple) or not all(type(m) is tuple for m in moves):
        moves = tuple((cell, code) for cell, code in moves)
    return _sequence_holds(spec_key(spec), moves, player)


@lru_cache(maxsize=1 << 14)
def _sequence_holds(game: str | GameSpec, moves: tuple[tuple[int, str], ...], player: int) -> bool:
    spec = spec_of(game)
    if spec.owner_feature is not None and not spec.stacking:
        quick = _sequence_by_masks(game, moves, player)
        if quick is not None:
            return quick
    board = Board.empty(spec)
    smallest = _smallest_win(game)
    index = spec.feature_index(spec.owner_feature) if spec.owner_feature else None
    placed: dict[str | None, int] = {}  # pieces placed, by owner (None: shared pieces)
    held: dict[str, int] = {}  # the cells each owner holds, while every move is on an empty one
    through = not spec.stacking
    for step, (cell, code) in enumerate(moves):
        # Nobody has won before this move, so on an empty cell of a game without stacks
        # a win now holds the cell just played: every other place is as it was, or
        # lengthened or closed by this piece (exact, blocked), which wins nothing new.
        through = through and not board.cells[cell]
        board = board.place(cell, code)
        owner = code[index] if index is not None else None
        placed[owner] = placed.get(owner, 0) + 1
        if owner is not None:
            held[owner] = held.get(owner, 0) | 1 << cell
        if step == len(moves) - 1 or max(placed.values()) < smallest:
            continue  # a win needs a place's every cell holding a piece of one owner
        for p in spec.players:
            if placed.get(p.owns, 0) < smallest:
                continue
            if (
                _wins_through(game, board, p.id, cell, held)
                if through
                else is_win(spec, board, p.id)
            ):
                return False
    return bool(moves) and is_win(spec, board, player)


@cache
def _sides(game: str | GameSpec) -> tuple[int, tuple[tuple[int, str, str], ...]]:
    """Where a piece's code says whose it is, and per player (id, what they own, what the
    other player owns)."""
    spec = spec_of(game)
    index = spec.feature_index(spec.owner_feature or "")
    sides = tuple((p.id, p.owns or "", spec.opponent(p.id).owns or "") for p in spec.players)
    return index, sides


def _owners(game: str | GameSpec, player: int) -> tuple[str, str]:
    """What `player` owns and what the other player owns (KeyError: no such player)."""
    for side, own, other in _sides(game)[1]:
        if side == player:
            return own, other
    raise KeyError(player)


def _sequence_by_masks(
    game: str | GameSpec, moves: tuple[tuple[int, str], ...], player: int
) -> bool | None:
    """`_sequence_holds` of a game of one player's pieces without stacks, read as what
    each owner holds (bitmasks) and never built as boards; None when a move lands on a
    taken cell (then the boards are built). Nobody has won before a move, so a win after
    it holds the cell just played (see `_sequence_holds`): the last move too is judged
    at the places through its cell alone."""
    if not moves:
        return False
    index, sides = _sides(game)
    smallest = _smallest_win(game)
    through = _masks_through(game)
    held: dict[str, int] = {}
    taken = 0
    last = len(moves) - 1
    for step, (cell, code) in enumerate(moves):
        bit = 1 << cell
        if taken & bit:
            return None
        taken |= bit
        owner = code[index]
        held[owner] = held.get(owner, 0) | bit
        if step == last:
            break
        for _, own, other in sides:
            mine = held.get(own, 0)
            if mine.bit_count() < smallest:
                continue  # a win needs a place's every cell holding a piece of one owner
            if _wins_at(through[cell], mine, held.get(other, 0)):
                return False
    cell = moves[last][0]
    for side, own, other in sides:
        if side == player:
            return _wins_at(through[cell], held.get(own, 0), held.get(other, 0))
    return None  # no such player: the boards' reading says so


@cache
def _smallest_win(game: str | GameSpec) -> int:
    """The fewest cells any way to win has: no player wins with fewer pieces of theirs
    on the board (with shared pieces, fewer pieces at all)."""
    spec = spec_of(game)
    return min(len(place.cells) for _, place in game_places(spec))


def claim_holds(spec: GameSpec, boards: Iterable[Board], claim: Claim, player: int) -> bool:
    """The claim judged board by board, up to the first board that settles it."""
    wins = (is_win(spec, b, player) for b in boards)
    if claim == "all":
        return all(wins)
    if claim == "none":
        return not any(wins)
    return not all(wins)


def _code(spec: GameSpec, feature: str, value: str) -> str:
    index = spec.feature_index(feature)
    return "".join(value if i == index else WILDCARD for i in range(len(spec.features)))


def _place_patterns(spec: GameSpec, player: int, win: WinShape, place: Place) -> list[Pattern]:
    if win.share == "feature":
        names = win.features or tuple(f.name for f in spec.piece_features())
        return [
            tuple((cell, _code(spec, n, v)) for cell in place.cells)
            for n in names
            for v in spec.feature(n).values
        ]
    assert spec.owner_feature is not None
    own = _code(spec, spec.owner_feature, spec.player(player).owns or "")
    other = _code(spec, spec.owner_feature, spec.opponent(player).owns or "")
    base = [(cell, own) for cell in place.cells]
    ends = [e for e in place.ends if e is not None]
    if win.exact:
        base += [(end, NOT + own) for end in ends]
    if not win.blocked or len(ends) < 2:
        return [tuple(sorted(base))]
    return [tuple(sorted([*base, (end, NOT + other)])) for end in ends]


@cache
def true_patterns(spec: GameSpec, player: int) -> tuple[Pattern, ...]:
    """Every true minimal win pattern for `player`, as (cell, code) constraints."""
    found: dict[Pattern, None] = {}
    for win, place in game_places(spec):
        for pattern in _place_patterns(spec, player, win, place):
            found.setdefault(pattern)
    return tuple(found)


def positive_cells(pattern: Pattern) -> tuple[int, ...]:
    return tuple(sorted(c for c, code in pattern if not code.startswith(NOT)))


@lru_cache(maxsize=1 << 16)
def _general(general: str, specific: str) -> bool:
    """Every piece matching `specific` matches `general` (kept: a game has few codes,
    and scoring asks of every known pattern against every true one)."""
    return all(
        g == WILDCARD or (s != WILDCARD and g == s) for g, s in zip(general, specific, strict=True)
    )


@lru_cache(maxsize=1 << 16)
def _disjoint(one: str, two: str) -> bool:
    return any(a != WILDCARD and b != WILDCARD and a != b for a, b in zip(one, two, strict=True))


def _by_cell(pattern: Pattern) -> dict[int, list[str]]:
    have: dict[int, list[str]] = {}
    for cell, code in pattern:
        have.setdefault(cell, []).append(code)
    return have


def implies(specific: Pattern, general: Pattern) -> bool:
    """Every board that matches `specific` matches `general`."""
    return _implied(_by_cell(specific), general)


def _implied(have: dict[int, list[str]], general: Pattern) -> bool:
    """`implies`, the specific pattern's codes by cell (`_by_cell`) read once for many."""
    for cell, code in general:
        codes = have.get(cell, [])
        if code.startswith(NOT):
            banned = code[1:]
            if not any(
                (c.startswith(NOT) and _general(c[1:], banned))
                or (not c.startswith(NOT) and _disjoint(c, banned))
                for c in codes
            ):
                return False
        elif not any(not c.startswith(NOT) and _general(code, c) for c in codes):
            return False
    return True


def covers(robot: Pattern, true: Pattern) -> bool:
    """The robot's pattern accepts every instance of the true one."""
    return implies(true, robot)


class CellIndex(dict[tuple[int, ...], list[Pattern]]):
    """Patterns by the cells their pieces stand on, with the smallest size among them."""

    smallest: int = 0


def by_cells(patterns: Iterable[Pattern]) -> CellIndex:
    index = CellIndex()
    for pattern in patterns:
        index.setdefault(positive_cells(pattern), []).append(pattern)
    index.smallest = min((len(k) for k in index), default=0)
    return index


def _within(index: CellIndex, cells: tuple[int, ...]) -> list[Pattern]:
    """Patterns whose pieces lie on `cells`: those on exactly these cells, then smaller ones."""
    found = list(index.get(cells, ()))
    if index.smallest >= len(cells):
        return found
    inside = set(cells)
    for key, patterns in index.items():
        if len(key) < len(cells) and inside.issuperset(key):
            found += patterns
    return found


def covered_by(truth: Pattern, known: CellIndex) -> bool:
    """`covers` over many known patterns, looking only at those inside the truth's cells."""
    have = _by_cell(truth)
    return any(_implied(have, r) for r in _within(known, positive_cells(truth)))


def is_true_win(robot: Pattern, truths: CellIndex) -> bool:
    """Every instance of the robot's pattern is a win: some true pattern lies inside it."""
    return any(implies(robot, t) for t in _within(truths, positive_cells(robot)))


@lru_cache(maxsize=256)
def uncovered(spec: GameSpec, player: int, known: tuple[Pattern, ...]) -> tuple[Pattern, ...]:
    """The true patterns none of `known` covers, in `true_patterns` order: what a teacher
    may still demonstrate. Cached (bounded): every session of an evaluation asks it of the
    same few sets of known patterns."""
    index = by_cells(known)
    return tuple(t for t in true_patterns(spec, player) if not covered_by(t, index))


@lru_cache(maxsize=256)
def coverage_counts(spec: GameSpec, player: int, recognised: frozenset[Pattern]) -> tuple[int, int]:
    """(true patterns recognised, recognised patterns that are true wins): the two counts
    of coverage and precision, cached (bounded) since many sessions end knowing the same."""
    ordered = sorted(recognised)
    known = by_cells(ordered)
    covered = sum(covered_by(t, known) for t in true_patterns(spec, player))
    truth_index = by_cells(true_patterns(spec, player))
    return covered, sum(is_true_win(r, truth_index) for r in ordered)

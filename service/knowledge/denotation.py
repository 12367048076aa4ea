"""What a question is about: the set of concrete boards it denotes and the claim it makes.

Every question is answered by judging boards, so the same teacher works for every game and
a person can be shown exactly what is being asked. Every board here is physically valid
for its game (see `realize`); a variation that cannot stand on the table is never shown.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from functools import lru_cache
from itertools import combinations, product

from showme.schema.acts import Claim, RequestInfo, RequestOtherPlayer, RobotAct
from showme.schema.board import Board
from showme.schema.functions import (
    AddPiece,
    Function,
    Permute,
    RemovePiece,
    ReplacePieces,
    Rotate,
    Translate,
    WinProperty,
)
from showme.schema.game import GameSpec, game_spec, spec_key, spec_of
from showme.service.knowledge.extension import Moves, closure
from showme.service.knowledge.geometry import (
    Pattern,
    Placement,
    continuation,
    rotate,
    translate,
)
from showme.service.knowledge.learner import LearnerState
from showme.service.knowledge.realize import realize, stack_onto
from showme.service.knowledge.rules import Rule, carried_features, rule_features

Denotation = tuple[tuple[Board, ...], Claim]
NO_MOVES = Moves()
#: `WinProperty(free)`, asked only as a picture: the demonstration with every feature the
#: rule believes free changed at one piece ("is this still a win?", `verification`).
FREE_FEATURES = "free"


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


def shifted_patterns(
    spec: GameSpec, base: Pattern, shifts: Sequence[Function], held: Moves = NO_MOVES
) -> list[Pattern]:
    """The closure for `All` functions (base included), together with the moves the rule
    already holds (`held`): exactly what a yes would make it recognise, so a turn asked
    about a square near the edge also shows the squares it would turn elsewhere. One
    moved pattern for a concrete function."""
    return list(each_shifted(spec, base, shifts, held))


def each_shifted(
    spec: GameSpec, base: Pattern, shifts: Sequence[Function], held: Moves = NO_MOVES
) -> Iterator[Pattern]:
    """`shifted_patterns` one at a time, in order: a search for the first board of a
    question (`showing`) reads two or three of a closure of dozens."""
    for f in shifts:
        if isinstance(f, Translate) and f.offset is not None:
            moved = translate(base, f.offset, spec.rows, spec.cols)
            if moved:
                yield moved
            return
        if isinstance(f, Rotate) and f.angle is not None:
            turned = rotate(base, f.angle, spec.rows, spec.cols)
            if turned:
                yield turned
            return
    moves = Moves(
        translate_all=any(isinstance(f, Translate) for f in shifts),
        rotate_all=any(isinstance(f, Rotate) for f in shifts),
    )
    if moves.any():
        moves = moves.union(held)
    members = closure(base, moves, spec.rows, spec.cols)
    yield base
    for member in _by_key(members):
        if member != base:
            yield member


@lru_cache(maxsize=1 << 12)
def _by_key(members: frozenset[Pattern]) -> tuple[Pattern, ...]:
    """A closure's members in the order of what they show; one closure serves every
    translation of a base (`extension.closure`), so it is sorted once for all of them.
    With the base put first, this is the order of (not the base, key), ties as found."""
    return tuple(sorted(members, key=Pattern.key))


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
    congruent = _cell_sets(
        closure(base, Moves(translate_all=True, rotate_all=True), spec.rows, spec.cols)
    )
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


def _boards(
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


def _property(spec: GameSpec, base: Pattern, free: frozenset[str], feature: str) -> Denotation:
    if feature == "as_before":  # `free`: what the first rule's features say is free here
        changed = [c for name in sorted(free) for c in varied(spec, base, frozenset(), name)]
        return tuple(_boards(spec, changed, like=base)), "all"
    if feature == "shared":
        return tuple(_boards(spec, reshared(spec, base, free), like=base)), "all"
    if feature == "longer":
        if spec.owner_feature is None:
            return (), "all"
        for candidates in lengthened(spec, base):
            boards = _boards(spec, candidates, like=base)
            if boards:
                return tuple(boards), "all"
        return (), "all"
    if feature == "quantity":
        return tuple(_boards(spec, reduced(base), like=base)), "none"
    if feature == "pattern":
        return tuple(_boards(spec, rearranged(spec, base), like=base)), "none"
    return tuple(_boards(spec, varied(spec, base, free, feature), like=base)), "not_all"


def _all_free_changed(spec: GameSpec, base: Pattern, free: frozenset[str]) -> list[Placement]:
    """The pattern with every free feature of its first piece set to another value."""
    pieces = sorted(base.pieces)
    cell, code = pieces[0]
    chars = list(code)
    for name in sorted(free):
        index = spec.feature_index(name)
        chars[index] = next(v for v in spec.feature(name).values if v != code[index])
    return [(cell, "".join(chars)), *pieces[1:]]


def _pictured(
    spec: GameSpec, base: Pattern, free: frozenset[str], player: int, act: RequestInfo
) -> Denotation:
    """A picture that checks several beliefs at once (`verification`): the pattern turned
    and moved as the functions say, with every free feature changed at one piece
    (`WinProperty(free)`), or the line made longer, or the verbal question's first board
    for another property; with `AddPiece(position)`, one of the other player's pieces
    there. One board, claimed to be a win."""
    placed: Pattern | None = base
    for f in act.functions:
        if placed is not None and isinstance(f, Rotate) and f.angle is not None:
            placed = rotate(placed, f.angle, spec.rows, spec.cols)
        elif placed is not None and isinstance(f, Translate) and f.offset is not None:
            placed = translate(placed, f.offset, spec.rows, spec.cols)
    if placed is None:
        return (), "all"
    adds = [f for f in act.functions if isinstance(f, AddPiece)]
    spare = 1 if adds else 0
    groups: Sequence[Sequence[Sequence[Placement]]] = [[sorted(placed.pieces)]]
    for f in act.functions:
        if isinstance(f, WinProperty) and f.feature == FREE_FEATURES:
            groups = [[_all_free_changed(spec, placed, free)]] if free else []
        elif isinstance(f, WinProperty) and f.feature == "longer":
            groups = lengthened(spec, placed) if spec.owner_feature is not None else []
        elif isinstance(f, WinProperty) and f.feature == "shared":
            groups = [reshared(spec, placed, free)]
        elif isinstance(f, ReplacePieces):
            groups = [replaced(spec, placed, f.feature)]
    for group in groups:
        boards = _boards(spec, group, spare)
        for add in adds:
            boards = [a for b in boards[:1] for a in additions(spec, b, player, add.position)]
        if boards:
            return (boards[0],), "all"
    return (), "all"


def _pictures(act: RequestInfo) -> bool:
    """Whether a visual question is a verification picture (not the visual policy's)."""
    return len(act.functions) > 1 or isinstance(act.functions[0], WinProperty | ReplacePieces)


def _request_info(
    spec: GameSpec,
    base: Pattern,
    free: frozenset[str],
    player: int,
    act: RequestInfo,
    held: Moves,
) -> Denotation:
    if act.visual and _pictures(act):
        return _pictured(spec, base, free, player, act)
    for f in act.functions:
        if f.kind == "WinProperty":
            return _property(spec, base, free, f.feature)
        if f.kind == "ReplacePieces":
            return tuple(_boards(spec, replaced(spec, base, f.feature))), "all"
    shifts = [f for f in act.functions if isinstance(f, Translate | Rotate | Permute)]
    patterns = shifted_patterns(spec, base, shifts, held)
    claim: Claim = "all"
    adds = any(isinstance(f, AddPiece) for f in act.functions)
    boards = _boards(spec, [sorted(p.pieces) for p in patterns], 1 if adds else 0)
    for f in act.functions:
        if isinstance(f, RemovePiece):
            candidates = [r for p in patterns for r in reduced(p, f.position)]
            boards = _boards(spec, candidates, like=base)
            claim = "all" if act.visual else "none"
        elif isinstance(f, AddPiece):
            boards = [a for b in boards for a in additions(spec, b, player, f.position)]
    return tuple(boards), claim


@lru_cache(maxsize=1 << 14)
def _denote(
    game: str,
    base: Pattern,
    free: frozenset[str],
    player: int,
    act: RequestInfo | RequestOtherPlayer,
    held: Moves = NO_MOVES,
) -> Denotation:
    spec = game_spec(game)
    if isinstance(act, RequestOtherPlayer):
        board = realize(spec, base.pieces, spare=1)
        return tuple(additions(spec, board, player) if board else []), "all"
    return _request_info(spec, base, free, player, act, held)


def free_features_of(state: LearnerState, act: RequestInfo | RequestOtherPlayer) -> frozenset[str]:
    """The features a question about `act.rule` treats as free: the rule's own, or, for
    "as in my first way to win?", what the first rule's features say is free here."""
    rule = state.rule(act.rule)
    asks_transfer = isinstance(act, RequestInfo) and any(
        isinstance(f, WinProperty) and f.feature == "as_before" for f in act.functions
    )
    free, _ = (
        carried_features(state.spec, state.rules, rule)
        if asks_transfer
        else rule_features(state.spec, state.rules, rule)
    )
    return free


def held_moves(rule: Rule, act: RequestInfo) -> Moves:
    """The moves of `rule` a question takes for granted besides its own `All` shifts
    (`Rule.assumed_moves`: only those heard before the shifts it asks about)."""
    asked = [
        (f.kind.lower(), "All")
        for f in act.functions
        if (isinstance(f, Translate) and f.offset is None)
        or (isinstance(f, Rotate) and f.angle is None)
    ]
    return rule.assumed_moves(asked)


def denote(state: LearnerState, act: RobotAct) -> Denotation:
    """The boards and claim of a question; a pure function of the rule it is about, cached."""
    if isinstance(act, RequestOtherPlayer | RequestInfo):
        rule = state.rule(act.rule)
        free = free_features_of(state, act)
        held = held_moves(rule, act) if isinstance(act, RequestInfo) else NO_MOVES
        return _denote(state.game, rule.base, free, rule.player, act, held)
    return (), "all"

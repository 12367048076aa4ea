"""Turn a pattern into a board a teacher can be shown: a position of play of its game.

In Connect Four no disc floats, so every empty cell under a pattern disc gets a filler.
The robot cannot know every win in advance, so it colours fillers so that nothing new
looks like one: each filler takes the colour that makes the shorter run of equal pieces
through its cell (the other player's on a tie), and a board where fillers still line up
three of a kind is not shown at all. A pattern of any other shape than a straight line
(a square, an L) is also kept from being copied: no filler completes, with the pieces of
its colour, the pattern's shape turned or mirrored anywhere else. Then fillers are added
until the move counts alternate as in play (`_balanced`), placed far from the pattern
and never on top of it. The teacher judges the board exactly as shown.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Iterable
from functools import lru_cache

from showme.schema.board import Board, is_possible
from showme.schema.game import GameSpec, spec_key, spec_of
from showme.service.knowledge.geometry import Pattern, Placement

_DIRECTIONS = ((0, 1), (1, 0), (1, 1), (1, -1))
FILLER_RUN_LIMIT = 3


@lru_cache(maxsize=64)
def _rays(rows: int, cols: int) -> tuple[tuple[tuple[tuple[int, ...], ...], ...], ...]:
    """For every cell, per direction, the cells outward from it on either side: worked out
    once per board size, since the filler search asks for runs by the hundred thousand."""
    found = []
    for cell in range(rows * cols):
        row, col = divmod(cell, cols)
        per_direction = []
        for d_row, d_col in _DIRECTIONS:
            sides = []
            for sign in (1, -1):
                ray, r, c = [], row + sign * d_row, col + sign * d_col
                while 0 <= r < rows and 0 <= c < cols:
                    ray.append(r * cols + c)
                    r, c = r + sign * d_row, c + sign * d_col
                sides.append(tuple(ray))
            per_direction.append(tuple(sides))
        found.append(tuple(per_direction))
    return tuple(found)


def _runs_through(
    spec: GameSpec, tops: dict[int, str], cell: int, piece: str, among: set[int]
) -> tuple[int, int]:
    """The longest line of `piece` through `cell`, and the longest counting only cells
    in `among` (`cell` itself always counts, it is never looked up): both in one walk
    along the rays, since the filler search asks both of every cell it tries."""
    longest = longest_among = 1
    get = tops.get
    for sides in _rays(spec.rows, spec.cols)[cell]:
        run = run_among = 1
        for ray in sides:
            counting = True  # still on cells of `among` from `cell` outward
            for other in ray:
                if get(other) != piece:
                    break
                run += 1
                if counting:
                    if other in among:
                        run_among += 1
                    else:
                        counting = False
        if run > longest:
            longest = run
        if run_among > longest_among:
            longest_among = run_among
    return longest, longest_among


Copies = tuple[tuple[tuple[int, ...], ...], ...]
"""Per cell, the cells of every copy of a shape through it."""


def _fits(
    spec: GameSpec,
    tops: dict[int, str],
    cell: int,
    piece: str,
    fillers: set[int],
    limit: int,
    copies: Copies | None = None,
) -> tuple[bool, int]:
    """Whether a filler `piece` may stand at `cell`: it lines up fewer than `limit` in all
    and fewer than FILLER_RUN_LIMIT fillers, and completes no copy of the pattern's shape
    (`copies`); and the longest line it makes."""
    run, among = _runs_through(spec, tops, cell, piece, fillers)
    fits = run < limit and among < FILLER_RUN_LIMIT
    if fits and copies is not None:
        owner = spec.feature_index(spec.owner_feature or "")
        mine = piece[owner]
        for cells in copies[cell]:
            if all(c == cell or (c in tops and tops[c][owner] == mine) for c in cells):
                return False, run
    return fits, run


Shape = frozenset[tuple[int, int]]
"""Cells as (row, column) offsets from the lowest row and the leftmost column."""


def shape_of(spec: GameSpec, cells: Iterable[int]) -> Shape | None:
    """The shape whose copies a board of these cells keeps fillers from making (None: a
    straight line, which the run limits keep from being copied, or pieces that nobody
    owns)."""
    coords = [divmod(cell, spec.cols) for cell in cells]
    if spec.owner_feature is None or not coords:
        return None
    row0 = min(r for r, _ in coords)
    col0 = min(c for _, c in coords)
    shape = frozenset((r - row0, c - col0) for r, c in coords)
    return None if _straight(shape) else shape


def _shape_copies(spec: GameSpec, shape: Shape | None) -> Copies | None:
    """Every copy of the shape, turned by quarter turns and mirrored, through each cell."""
    return None if shape is None else _copies(spec.rows, spec.cols, shape)


def _straight(shape: frozenset[tuple[int, int]]) -> bool:
    first = min(shape)
    steps = [(r - first[0], c - first[1]) for r, c in shape if (r, c) != first]
    return any(all(r * dc == c * dr for r, c in steps) for dr, dc in _DIRECTIONS)


@lru_cache(maxsize=1 << 10)
def _copies(rows: int, cols: int, shape: frozenset[tuple[int, int]]) -> Copies:
    forms = set()
    for flip in (False, True):
        turned = [(r, -c) if flip else (r, c) for r, c in shape]
        for _ in range(4):
            turned = [(c, -r) for r, c in turned]
            low_r, low_c = min(r for r, _ in turned), min(c for _, c in turned)
            forms.add(frozenset((r - low_r, c - low_c) for r, c in turned))
    through: list[list[tuple[int, ...]]] = [[] for _ in range(rows * cols)]
    for form in forms:
        height = max(r for r, _ in form) + 1
        width = max(c for _, c in form) + 1
        for row in range(rows - height + 1):
            for col in range(cols - width + 1):
                cells = tuple(sorted((row + r) * cols + col + c for r, c in form))
                for cell in cells:
                    through[cell].append(cells)
    return tuple(tuple(found) for found in through)


def _filler_codes(spec: GameSpec, player_piece: str) -> tuple[str, str]:
    """The other player's piece first, then the player's own."""
    own = spec.owner_of(player_piece)
    other = next(v for v in spec.feature(spec.owner_feature or "").values if v != own)
    return other + player_piece[1:], player_piece


def _support(spec: GameSpec, pieces: dict[int, str], shape: Shape | None) -> dict[int, str] | None:
    """Fill every cell under a pattern piece; a filler may neither line up three fillers
    of one colour nor reach, with the pattern's pieces, as many in a line as the pattern
    has. Small backtracking search, since a greedy choice can paint itself into a corner."""
    player_piece = next(iter(pieces.values()))
    fillers = _filler_codes(spec, player_piece)
    limit = max(FILLER_RUN_LIMIT, len(pieces))
    highest: dict[int, int] = {}  # column -> the highest row a pattern piece sits in
    for cell in pieces:
        row, col = divmod(cell, spec.cols)
        highest[col] = max(row, highest.get(col, -1))
    holes = sorted(
        cell
        for col, top in highest.items()
        for cell in range(col, top * spec.cols + col, spec.cols)
        if cell not in pieces
    )
    tops = dict(pieces)
    filled: set[int] = set()
    copies = _shape_copies(spec, shape)

    # The recursion is handed itself (`again`) rather than reading its own name: a closure
    # that refers to itself is a cycle, left to the cycle collector after every search.
    def fill(again: Callable[..., bool], index: int) -> bool:
        if index == len(holes):
            return True
        cell = holes[index]
        options = []
        for rank, code in enumerate(fillers):
            # `filled`, not `filled | {cell}`: a run counts the cell itself, never looks it up
            fits, run = _fits(spec, tops, cell, code, filled, limit, copies)
            if fits:
                options.append((run, rank, code))
        for _, _, code in sorted(options):
            tops[cell] = code
            filled.add(cell)
            if again(again, index + 1):
                return True
            del tops[cell]
            filled.discard(cell)
        return False

    return tops if fill(fill, 0) else None


@lru_cache(maxsize=64)
def _king_distances(rows: int, cols: int) -> tuple[tuple[int, ...], ...]:
    """Per cell, its king distance to every cell: once per board size."""
    coords = [divmod(cell, cols) for cell in range(rows * cols)]
    return tuple(tuple(max(abs(r - q), abs(c - d)) for q, d in coords) for r, c in coords)


@lru_cache(maxsize=1 << 14)
def _by_distance(rows: int, cols: int, pattern: frozenset[int]) -> tuple[tuple[int, int], ...]:
    """Every cell off the pattern with its king distance to it, farthest first."""
    table = _king_distances(rows, cols)
    # Each cell's distance to the nearest pattern cell, column by column of the pattern
    # cells' rows of the (symmetric) table: one pass in C instead of a `min` per cell.
    nearest = list(map(min, zip(*(table[cell] for cell in pattern), strict=True)))
    ranked = sorted(  # (-distance, cell) sorts as it should, without a key per item
        (-nearest[cell], cell) for cell in range(rows * cols) if cell not in pattern
    )
    return tuple((cell, -negative) for negative, cell in ranked)


def _open_cells(
    spec: GameSpec,
    tops: dict[int, str],
    pattern: frozenset[int],
    order: tuple[tuple[int, int], ...],
    away: bool,
) -> Iterable[int]:
    """Where one more filler may stand: empty, resting on something under gravity, never
    above the pattern (its last piece was the last move); farthest from the pattern first,
    and (`away`) not next to it."""
    columns = {cell % spec.cols for cell in pattern}
    for cell, distance in order:
        if away and distance <= 1:
            break
        if cell in tops:
            continue
        if spec.gravity and cell >= spec.cols and cell - spec.cols not in tops:
            continue
        column = cell % spec.cols
        if (
            spec.gravity
            and column in columns
            and any(c in pattern for c in range(column, cell, spec.cols))
        ):
            continue
        yield cell


def _balanced(
    spec: GameSpec, tops: dict[int, str], pattern: set[int], spare: int, shape: Shape | None
) -> dict[int, str] | None:
    """Fillers until the move counts alternate as in play: the pattern's player made the
    last move, so the first player leads by one, the second by none, once the other
    player's `spare` pieces a question adds afterwards are on the board. A filler lines
    up nothing: no three fillers of a kind in a line, none of the player's beside the
    pattern."""
    if spec.owner_feature is None or not pattern:
        return tops
    index = spec.feature_index(spec.owner_feature)
    own = tops[min(pattern)][index]
    other = next(v for v in spec.feature(spec.owner_feature).values if v != own)
    target = (1 if spec.players[0].owns == own else 0) + spare
    placed = dict(tops)
    fillers = set(placed) - pattern
    order = _by_distance(spec.rows, spec.cols, frozenset(pattern))
    limit = max(FILLER_RUN_LIMIT, len(pattern))
    copies = _shape_copies(spec, shape)
    for _ in range(spec.cells):
        lead = sum(1 if p[index] == own else -1 for p in placed.values())
        if lead == target:
            return placed
        owner = other if lead > target else own
        used = Counter(placed.values())
        codes = [c for c, n in spec.supply if c[index] == owner and used[c] < n]
        choice = next(
            (
                (cell, code)
                for cell in _open_cells(spec, placed, frozenset(pattern), order, owner == own)
                for code in codes[:1]
                if _fits(spec, placed, cell, code, fillers, limit, copies)[0]
            ),
            None,
        )
        if choice is None:
            return None
        placed[choice[0]] = choice[1]
        fillers.add(choice[0])
    return None


@lru_cache(maxsize=1 << 16)
def _realize(
    game: str | GameSpec, pieces: tuple[Placement, ...], spare: int, shape: Shape | None
) -> Board | None:
    spec = spec_of(game)
    placed: dict[int, str] = dict(pieces)
    if spec.gravity and placed:
        supported = _support(spec, placed, shape)
        if supported is None:
            return None
        placed = supported
    balanced = _balanced(spec, placed, {cell for cell, _ in pieces}, spare, shape)
    if balanced is None:
        return None
    board = Board.from_pieces(spec, sorted(balanced.items()))
    return board if is_possible(spec, board) else None


def realize(
    spec: GameSpec, pieces: Iterable[Placement], spare: int = 0, like: Pattern | None = None
) -> Board | None:
    """The board showing these pieces as a position of play: supported where needed, the
    move counts alternating (`spare`: pieces of the other player still to be added by the
    question), no filler completing a copy of the shape of `like` (the rule a changed
    pattern is asked about; the pieces themselves when None); None when none can be
    shown."""
    placed = tuple(sorted(pieces))
    shape = shape_of(spec, like.cells if like is not None else [cell for cell, _ in placed])
    return _realize(spec_key(spec), placed, spare, shape)


def stack_onto(spec: GameSpec, board: Board, cell: int, piece: str) -> Board | None:
    """The board with one more piece at `cell`, if that is a legal placement; `board` is
    legal already and `piece` one the game still has to give, so only the cell is checked."""
    stack = board.cells[cell]
    if spec.gravity:
        below = cell - spec.cols
        if stack or (below >= 0 and not board.cells[below]):
            return None
    elif stack:
        if not spec.stacking:
            return None
        size = spec.feature_index("size")
        if piece[size] <= stack[-1][size]:
            return None
    return board.place(cell, piece)

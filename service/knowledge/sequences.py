"""Orders of play: what "does the order of my pieces matter?" shows.

Order is about play, not about boards: the question shows whole games, from the empty
board to the position the rule's pattern ends, that place the pattern's pieces in
different orders. Each is legal as the game's a-priori rules say: the players alternate
from the first, every piece goes on a cell that can take it (under gravity only above a
piece already there; a stack bottom first), pieces of the other player and supports come
whenever the mover has one to play, and the pattern's last piece is the last move. The
teacher judges each: it ends in a win at its last move, and reaches none before. A
vertical Connect Four line has one order of its own pieces, a row 24; a pattern of five
has 120, of which ORDERS, spread over all of them, are shown.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import lru_cache
from itertools import permutations

from showme.schema.board import Board
from showme.schema.game import GameSpec, game_spec
from showme.service.knowledge.geometry import Pattern
from showme.service.knowledge.realize import realize

Move = tuple[int, str]
PlaySequence = tuple[Move, ...]
ORDERS = 24
"""At most this many orders of the pattern's own pieces are shown."""
ENUMERATED = 720
"""Orders looked at before spreading (a pattern of six pieces at most, in full)."""


def pattern_orders(spec: GameSpec, cells: tuple[int, ...]) -> list[tuple[int, ...]]:
    """Orders of the pattern's own cells that gravity allows among themselves, spread
    evenly over all of them, at most ORDERS."""
    wanted = set(cells)
    legal: list[tuple[int, ...]] = []
    for order in permutations(sorted(cells)):
        placed: set[int] = set()
        for cell in order:
            below = cell - spec.cols
            if spec.gravity and below in wanted and below not in placed:
                break
            placed.add(cell)
        else:
            legal.append(order)
        if len(legal) >= ENUMERATED:
            break
    if len(legal) <= ORDERS:
        return legal
    return [legal[i * len(legal) // ORDERS] for i in range(ORDERS)]


def _mover(spec: GameSpec, code: str) -> int | None:
    """Whose piece this is (None: shared pieces, anyone's to play)."""
    owner = spec.owner_of(code)
    if owner is None:
        return None
    return next(p.id for p in spec.players if p.owns == owner)


def play_sequence(
    spec: GameSpec, board: Board, cells: tuple[int, ...], order: tuple[int, ...], player: int
) -> PlaySequence | None:
    """A whole legal game from the empty board to `board` in which `player` places the
    top pieces of `cells` in `order`, the last of them last of all (None: there is none).
    With shared pieces the pattern's pieces are anyone's to place, and it wins for
    whoever places the last."""
    search = _searcher(spec, board, cells, player)
    return search(order) if search is not None else None


Entry = tuple[int, Move, int | None, int]
"""A piece as the search reads it: its bit, its move, whose it is (None: anyone's) and
the bit it stands on (a piece below in its stack, or under gravity the cell below; 0:
nothing, -1: nothing can hold it)."""


def _searcher(
    spec: GameSpec, board: Board, cells: tuple[int, ...], player: int
) -> Callable[[tuple[int, ...]], PlaySequence | None] | None:
    """`play_sequence` for every order of one board's pattern: the board's pieces are
    read once, each order is a search of its own (None: no order has a game)."""
    pieces = [
        (cell, level, code)
        for cell, stack in enumerate(board.cells)
        for level, code in enumerate(stack)
    ]
    tops = {cell: len(board.cells[cell]) - 1 for cell in cells}
    players = [p.id for p in spec.players]
    shared = spec.owner_feature is None  # whoever completes the pattern wins (Quarto)
    if not pieces or (players[(len(pieces) - 1) % 2] != player and not shared):
        return None
    index = {(cell, level): i for i, (cell, level, _) in enumerate(pieces)}
    movers = {code: _mover(spec, code) for code in {code for _, _, code in pieces}}
    entries: list[Entry] = []
    for cell, level, code in pieces:
        need = 0
        below = cell - spec.cols
        if level > 0:
            need = 1 << index[(cell, level - 1)]
        elif spec.gravity and below >= 0:
            need = 1 << index[(below, 0)] if board.cells[below] else -1
        entries.append((1 << index[(cell, level)], (cell, code), movers[code], need))
    others = [entries[i] for i, (cell, level, _) in enumerate(pieces) if tops.get(cell) != level]
    # Per mover (as `players` lists them), the other pieces they may play, each as (bit,
    # move, bit it stands on); a piece nothing can hold (-1) is never played: not listed.
    plays = [
        [
            (bit, move, need)
            for bit, move, owner, need in others
            if owner in (None, mover) and need >= 0
        ]
        for mover in players
    ]
    last = len(pieces) - 1
    count = len(pieces)

    def run(order: tuple[int, ...]) -> PlaySequence | None:
        ordered = [entries[index[(cell, tops[cell])]] for cell in order]
        own = len(order)
        seen: set[int] = set()  # a mask says which pattern pieces are down, hence `done`
        found: list[Move] = []  # the moves of the game found, last first

        def search(again: Callable[..., bool], mask: int, step: int, done: int) -> bool:
            """The pattern's next piece first (never its last before the last move),
            then every other piece not yet placed, where it can stand, by whose it is.
            Handed itself (`again`): a closure that reads its own name is a cycle, left
            to the cycle collector after every order."""
            if step == count:
                return True
            if mask in seen:
                return False
            seen.add(mask)
            turn = step % 2
            if done < own and (done < own - 1 or step == last):
                bit, move, owner, need = ordered[done]
                if (
                    (owner is None or owner == players[turn])
                    and need >= 0
                    and mask & need == need
                    and again(again, mask | bit, step + 1, done + 1)
                ):
                    found.append(move)
                    return True
            for bit, move, need in plays[turn]:
                if mask & bit or mask & need != need:
                    continue
                if again(again, mask | bit, step + 1, done):
                    found.append(move)
                    return True
            return False

        return tuple(reversed(found)) if search(search, 0, 0, 0) else None

    return run


@lru_cache(maxsize=1 << 10)
def _sequences(game: str, base: Pattern, player: int) -> tuple[PlaySequence, ...]:
    spec = game_spec(game)
    board = realize(spec, sorted(base.pieces))
    if board is None:
        return ()
    search = _searcher(spec, board, base.cells, player)
    if search is None:
        return ()
    found = []
    for order in pattern_orders(spec, base.cells):
        sequence = search(order)
        if sequence is not None:
            found.append(sequence)
    return tuple(found)


def order_sequences(game: str, base: Pattern, player: int) -> tuple[PlaySequence, ...]:
    """The legal games that end in the rule's pattern, one per order of its own pieces:
    what a question about order shows (cached: the same pattern is asked about again)."""
    return _sequences(game, base, player)

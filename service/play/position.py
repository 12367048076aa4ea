"""The game's a-priori move rules, taken from its `GameSpec`: what the robot knows about
playing before anybody tells it how to win.

Gravity (a piece falls to the lowest empty cell of its column), supply (how many of each
piece there are), stacking (Gobblet: a larger piece may cover a smaller one), players and
turn order (they alternate; in a game of shared pieces, Quarto, the player who moves places
the piece the other one gave them and then gives one back). Nothing here knows a win rule.

A position is a plain tuple-backed value so that the search stays fast in pure Python:
stacks of piece ids, the remaining supply, one bitmask per feature value of the top
pieces (bit `cell` set: that cell's top piece has that value) and the mask of occupied
cells last. A move is `(cell, piece, give)`: `give` is the piece handed over in Quarto
(-1 elsewhere) and Quarto's opening move hands a piece over without placing one (cell -1).
"""

from __future__ import annotations

from typing import NamedTuple

from showme.schema.game import GameSpec

Move = tuple[int, int, int]
NO_PIECE = -1


class Position(NamedTuple):
    stacks: tuple[tuple[int, ...], ...]
    supply: tuple[int, ...]
    #: One mask per feature value (`MoveRules.key_of`), then the occupied cells.
    masks: tuple[int, ...]
    #: The id of the player to move.
    to_move: int
    #: Quarto: the piece the player to move must place (NO_PIECE elsewhere).
    given: int
    ply: int
    #: For each cell, the ply its top piece was placed at (-1: empty): what an order
    #: belief needs to judge whether a pattern was built in its order.
    placed: tuple[int, ...]


class MoveRules:
    """Legal moves and their effects for one game, from its spec alone."""

    def __init__(self, spec: GameSpec) -> None:
        self.spec = spec
        self.rows, self.cols, self.cells = spec.rows, spec.cols, spec.cells
        self.pieces: tuple[str, ...] = tuple(code for code, _ in spec.supply)
        keys = [(i, v) for i, f in enumerate(spec.features) for v in f.values]
        self.key_of: dict[tuple[int, str], int] = {k: n for n, k in enumerate(keys)}
        self.occupied_key = len(keys)
        self.piece_keys: tuple[tuple[int, ...], ...] = tuple(
            tuple(self.key_of[(i, v)] for i, v in enumerate(code)) for code in self.pieces
        )
        self.shared = spec.owner_feature is None
        self.player_ids = tuple(p.id for p in spec.players)
        self.own_pieces: dict[int, tuple[int, ...]] = {
            p.id: tuple(
                n
                for n, code in enumerate(self.pieces)
                if self.shared or spec.owner_of(code) == p.owns
            )
            for p in spec.players
        }
        size = spec.feature_index("size") if spec.stacking else None
        self.size: tuple[int, ...] = tuple(
            int(code[size]) if size is not None else 0 for code in self.pieces
        )

    def initial(self) -> Position:
        return Position(
            stacks=((),) * self.cells,
            supply=tuple(n for _, n in self.spec.supply),
            masks=(0,) * (self.occupied_key + 1),
            to_move=self.player_ids[0],
            given=NO_PIECE,
            ply=0,
            placed=(-1,) * self.cells,
        )

    def other(self, player: int) -> int:
        first, second = self.player_ids
        return second if player == first else first

    def target_cells(self, pos: Position, piece: int) -> list[int]:
        stacks = pos.stacks
        if self.spec.gravity:
            found = []
            for col in range(self.cols):
                for cell in range(col, self.cells, self.cols):
                    if not stacks[cell]:
                        found.append(cell)
                        break
            return found
        if self.spec.stacking:
            size = self.size[piece]
            return [
                c for c in range(self.cells) if not stacks[c] or self.size[stacks[c][-1]] < size
            ]
        return [c for c in range(self.cells) if not stacks[c]]

    def moves(self, pos: Position) -> list[Move]:
        """Every legal move of the player to move; empty when the game can go no further."""
        if self.shared:
            return self._shared_moves(pos)
        found: list[Move] = []
        for piece in self.own_pieces[pos.to_move]:
            if pos.supply[piece] > 0:
                found += [(cell, piece, NO_PIECE) for cell in self.target_cells(pos, piece)]
        return found

    def _shared_moves(self, pos: Position) -> list[Move]:
        if pos.given == NO_PIECE:
            if pos.ply > 0:
                return []
            return [(NO_PIECE, NO_PIECE, g) for g, n in enumerate(pos.supply) if n > 0]
        left = [g for g, n in enumerate(pos.supply) if n > 0 and g != pos.given]
        gives = left or [NO_PIECE]
        return [
            (cell, pos.given, give) for cell in self.target_cells(pos, pos.given) for give in gives
        ]

    def play(self, pos: Position, move: Move) -> Position:
        cell, piece, give = move
        stacks, supply, masks, placed = pos.stacks, pos.supply, pos.masks, pos.placed
        if cell != NO_PIECE:
            bit = 1 << cell
            new_masks = list(masks)
            stack = stacks[cell]
            if stack:
                for key in self.piece_keys[stack[-1]]:
                    new_masks[key] &= ~bit
            for key in self.piece_keys[piece]:
                new_masks[key] |= bit
            new_masks[self.occupied_key] |= bit
            masks = tuple(new_masks)
            stacks = (*stacks[:cell], (*stack, piece), *stacks[cell + 1 :])
            if not self.shared:
                supply = (*supply[:piece], supply[piece] - 1, *supply[piece + 1 :])
            placed = (*placed[:cell], pos.ply, *placed[cell + 1 :])
        if self.shared and give != NO_PIECE:
            supply = (*supply[:give], 0, *supply[give + 1 :])
        return Position(
            stacks=stacks,
            supply=supply,
            masks=masks,
            to_move=self.other(pos.to_move),
            given=give,
            ply=pos.ply + 1,
            placed=placed,
        )

    def tops(self, pos: Position) -> dict[int, str]:
        return {c: self.pieces[s[-1]] for c, s in enumerate(pos.stacks) if s}

    def label(self, move: Move) -> int | list[int | str | None]:
        """A move as a record shows it: a column under gravity, a cell where no piece choice
        is left to make, else `[cell, piece, given piece]` with piece codes."""
        cell, piece, give = move
        if self.spec.gravity:
            return cell % self.cols
        if len(self.pieces) == 2 and not self.shared:
            return cell
        return [
            None if cell == NO_PIECE else cell,
            None if piece == NO_PIECE else self.pieces[piece],
            None if give == NO_PIECE else self.pieces[give],
        ]

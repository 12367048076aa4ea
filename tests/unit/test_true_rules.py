"""The true rules, evaluated apart from the learner: a random-play conformance test drives
every game to its end, and hand-checked boards pin the variants' differences."""

import random

import pytest

from showme.clients.simulated.rules import (
    implies,
    is_win,
    true_patterns,
    winning_lines,
)
from showme.schema.board import Board, board_problems
from showme.schema.game import GameSpec, builtin_games, game_spec
from showme.schema.notation import parse_board


def _matches(spec: GameSpec, board: Board, pattern: tuple[tuple[int, str], ...]) -> bool:
    """A board matches a pattern: the board written as a fully specific pattern (every
    piece seen, every empty cell matching nothing) implies it."""
    concrete = tuple((cell, stack[-1]) for cell, stack in enumerate(board.cells) if stack)
    nothing = "~" + "*" * len(spec.features)
    empty = tuple((cell, nothing) for cell, stack in enumerate(board.cells) if not stack)
    return implies(tuple(sorted(concrete + empty)), pattern)


def _legal_moves(spec: GameSpec, board: Board, player: int) -> list[tuple[int, str]]:
    used = board.piece_count()
    owner = spec.player(player).owns
    codes = [
        c for c, n in spec.supply if used[c] < n and (owner is None or spec.owner_of(c) == owner)
    ]
    if not spec.gravity and not spec.stacking:
        return [
            (cell, code)
            for cell in range(spec.cells)
            if not board.cells[cell]
            for code in codes[:1]
        ]
    moves = []
    for cell in range(spec.cells):
        for code in codes:
            after = board.place(cell, code)
            if not board_problems(spec, after):
                moves.append((cell, code))
    return moves


@pytest.mark.parametrize("name", [g for g in builtin_games() if g != "gomoku"] + ["gomoku"])
def test_random_play_ends_in_a_win_the_patterns_agree_on(name: str) -> None:
    """Play random legal moves until someone wins or nobody can move. The evaluator
    (places on the board, judged directly) and the true minimal patterns (constraints
    matched against the board) are two computations of one rule: they must agree on
    every position of every game."""
    spec = game_spec(name)
    rng = random.Random(name)
    patterns = {p: true_patterns(spec, p) for p in (1, 2)}
    big = spec.cells > 100
    games, every = (2, 12) if big else (12, 1)
    wins = 0
    for _ in range(games):
        board = Board.empty(spec)
        player = 1
        for move in range(spec.cells * 2):
            moves = _legal_moves(spec, board, player)
            if not moves:
                break
            board = board.place(*rng.choice(moves))
            over = is_win(spec, board, 1) or is_win(spec, board, 2)
            if over or move % every == 0:
                for side in (1, 2):
                    by_patterns = any(_matches(spec, board, t) for t in patterns[side])
                    assert is_win(spec, board, side) == by_patterns, (name, side, board)
            if over:
                wins += 1
                break
            player = 3 - player
    assert wins > 0


def test_connect4_straight_has_no_diagonal_win() -> None:
    spec = game_spec("connect4-straight")
    diagonal = parse_board(spec, "YRRR.../.YRR.../..YR.../...Y.../......./.......")
    assert not is_win(spec, diagonal, 1)
    assert is_win(game_spec("connect4"), diagonal, 1)
    assert len(true_patterns(spec, 1)) == 24 + 21


def test_gomoku_wins_with_exactly_five() -> None:
    spec = game_spec("gomoku")
    five = Board.from_pieces(spec, [(16 + i, "B") for i in range(5)])
    six = Board.from_pieces(spec, [(16 + i, "B") for i in range(6)])
    assert winning_lines(spec, five, 1) == (tuple(16 + i for i in range(5)),)
    assert not is_win(spec, six, 1)
    capped = five.place(21, "W")  # the other player's stone at the end does not matter
    assert is_win(spec, capped, 1)


def test_quarto_squares_win_only_in_the_variant() -> None:
    square = [(0, "TDRF"), (1, "TLQH"), (4, "TDQH"), (5, "TLRF")]  # all tall
    for name, wins in (("quarto-squares", True), ("quarto", False)):
        spec = game_spec(name)
        assert is_win(spec, Board.from_pieces(spec, square), 1) == wins


def test_tictactoe_4x4_wins_with_three() -> None:
    spec = game_spec("tictactoe-4x4")
    assert is_win(spec, Board.from_pieces(spec, [(5, "X"), (10, "X"), (15, "X")]), 1)
    assert len(true_patterns(spec, 1)) == 8 + 8 + 4 + 4

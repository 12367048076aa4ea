"""The true rules, evaluated apart from the learner: a random-play conformance test drives
every game to its end, and hand-checked boards pin the variants' differences."""

import random

import pytest

from showme.clients.simulated.rules import (
    game_places,
    held_cells,
    implies,
    is_win,
    sequence_holds,
    somebody_wins_through,
    true_patterns,
    winning_lines,
)
from showme.clients.simulated.true_rules import true_rules
from showme.schema.board import Board, board_problems
from showme.schema.game import GameSpec, builtin_games, game_spec
from showme.schema.notation import parse_board
from showme.service.knowledge.rules import piece_matches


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


@pytest.mark.slow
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


def _lines_by_sets(spec: GameSpec, board: Board, player: int) -> tuple[tuple[int, ...], ...]:
    """`winning_lines` as the rules read, with sets: a second implementation to hold the
    judge's bitmasks to (every place all the player's, not lengthened by more of theirs
    when exact, not closed at both ends by the other's when blocked)."""
    if spec.owner_feature is None:
        found = set()
        for win, place in game_places(spec):
            tops = [board.top(c) for c in place.cells]
            names = win.features or tuple(f.name for f in spec.piece_features())
            indices = [spec.feature_index(n) for n in names]
            if all(tops) and any(len({t[i] for t in tops if t}) == 1 for i in indices):
                found.add(place.cells)
        return tuple(sorted(found))
    index = spec.feature_index(spec.owner_feature)
    any_piece = true_rules(spec).covering == "any"

    def held(owner: str | None) -> set[int]:
        return {
            c
            for c, stack in enumerate(board.cells)
            if stack
            and (owner in {p[index] for p in stack} if any_piece else stack[-1][index] == owner)
        }

    mine, theirs = held(spec.player(player).owns), held(spec.opponent(player).owns)
    found = set()
    for win, place in game_places(spec):
        if not mine.issuperset(place.cells):
            continue
        if win.exact and any(e in mine for e in place.ends if e is not None):
            continue
        if win.blocked and all(e is not None and e in theirs for e in place.ends):
            continue
        found.add(place.cells)
    return tuple(sorted(found))


def random_board(spec: GameSpec, rng: random.Random, most: int) -> Board:
    """Up to `most` random pieces on random cells, stacked where a cell comes twice
    (illegal boards too: the judge judges what it is shown)."""
    codes = [c for c, _ in spec.supply]
    pieces = [(rng.randrange(spec.cells), rng.choice(codes)) for _ in range(rng.randint(0, most))]
    return Board.from_pieces(spec, pieces)


def _planted_moves(spec: GameSpec, rng: random.Random) -> list[tuple[int, str]]:
    """A few random pieces, then a true pattern of the first player's, its last cell last."""
    codes = [c for c, _ in spec.supply]
    pattern = [(c, code) for c, code in rng.choice(true_patterns(spec, 1)) if "~" not in code]
    pieces = [
        (cell, rng.choice([c for c in codes if piece_matches(code, c)])) for cell, code in pattern
    ]
    others = [c for c in range(spec.cells) if c not in {cell for cell, _ in pattern}]
    before = [(cell, rng.choice(codes)) for cell in rng.sample(others, rng.randint(0, 6))]
    return before + rng.sample(pieces[:-1], len(pieces) - 1) + pieces[-1:]


def _random_moves(spec: GameSpec, rng: random.Random, repeats: bool) -> list[tuple[int, str]]:
    codes = [c for c, _ in spec.supply]
    count = rng.randint(1, min(spec.cells, 30))
    cells = (
        [rng.randrange(spec.cells) for _ in range(count)]
        if repeats
        else rng.sample(range(spec.cells), count)
    )
    return [(cell, rng.choice(codes)) for cell in cells]


@pytest.mark.slow
@pytest.mark.parametrize("name", builtin_games())
def test_the_judge_agrees_with_the_rules_read_with_sets(name: str) -> None:
    """Random boards, dense and stacked ones among them (illegal ones too: the judge
    judges what it is shown), give the same wins both ways, for both players."""
    spec = game_spec(name)
    rng = random.Random(f"judge:{name}")
    wins = 0
    for _ in range(400):
        board = random_board(spec, rng, 2 * spec.cells)
        for player in spec.players:
            expected = _lines_by_sets(spec, board, player.id)
            assert winning_lines(spec, board, player.id) == expected
            wins += bool(expected)
    assert wins > 20  # the boards are not all without a win


@pytest.mark.slow
@pytest.mark.parametrize("name", builtin_games())
def test_a_game_move_by_move_is_judged_as_its_every_board(name: str) -> None:
    """`sequence_holds` looks only where a win can have appeared (enough pieces, the
    places through the move); judged on every whole board instead, random games (on
    empty cells, or playing on taken ones) and games ending in a true pattern give the
    same answer."""
    spec = game_spec(name)
    rng = random.Random(f"games:{name}")
    held = 0
    for index in range(600):
        planted = index % 3 == 2
        moves = _planted_moves(spec, rng) if planted else _random_moves(spec, rng, index % 2 == 1)
        for player in spec.players:
            board = Board.empty(spec)
            expected = True
            for step, (cell, code) in enumerate(moves):
                board = board.place(cell, code)
                if step < len(moves) - 1 and any(
                    _lines_by_sets(spec, board, p.id) for p in spec.players
                ):
                    expected = False
                    break
            expected = expected and bool(_lines_by_sets(spec, board, player.id))
            assert sequence_holds(spec, moves, player.id) == expected
            held += expected
    assert held > 0


@pytest.mark.slow
@pytest.mark.parametrize(
    "name", [g for g in builtin_games() if game_spec(g).owner_feature is not None]
)
def test_one_more_piece_wins_only_where_it_stands(name: str) -> None:
    """What the filler search of positions relies on (`positions._still_only_win`): after
    one piece goes on an empty cell, `somebody_wins_through` that cell says whether a win
    through it appeared, for either player, and every other win was there before; both
    held to the rules read with sets, on random boards (stacked ones too) of every game
    of players' pieces."""
    spec = game_spec(name)
    rng = random.Random(f"through:{name}")
    codes = [c for c, _ in spec.supply]
    through = 0
    for _ in range(400):
        before = random_board(spec, rng, 2 * spec.cells)
        empty = [c for c in range(spec.cells) if not before.cells[c]]
        if not empty:
            continue
        cell = rng.choice(empty)
        after = before.place(cell, rng.choice(codes))
        somebody = False
        for player in spec.players:
            lines = _lines_by_sets(spec, after, player.id)
            somebody = somebody or any(cell in line for line in lines)
            elsewhere = {line for line in lines if cell not in line}
            assert elsewhere <= set(_lines_by_sets(spec, before, player.id))
        assert somebody_wins_through(spec, cell, held_cells(spec, after)) == somebody
        through += somebody
    assert through > 10  # some pieces do complete a win

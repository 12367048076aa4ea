"""Every demonstration is a position of play: supported, the move counts alternating as
in a game, and the shown win the only one on the board, for either player."""

import random

import pytest

from showme.clients.evaluation.sessions import run_session
from showme.clients.simulated.positions import _only_win, _still_only_win
from showme.clients.simulated.rules import held_cells, true_patterns, winning_lines
from showme.schema.board import Board, board_problems
from showme.schema.events import DemonstrationObserved
from showme.schema.game import builtin_games, game_spec


def _counts(spec, board):  # type: ignore[no-untyped-def]
    counts = {p.owns: 0 for p in spec.players}
    for piece, n in board.piece_count().items():
        counts[spec.owner_of(piece)] += n
    return counts


@pytest.mark.parametrize("name", [g for g in builtin_games() if g not in ("gomoku",)])
@pytest.mark.parametrize("policy", ["best", "semi-random"])
def test_demonstrations_are_positions_of_play_with_one_win(name: str, policy: str) -> None:
    spec = game_spec(name)
    shown = 0
    for seed in range(1, 4):
        result = run_session(name, policy, seed, max_turns=25)
        for event in result.events:
            if not isinstance(event, DemonstrationObserved):
                continue
            demo = event.demonstration
            board = demo.board
            assert board_problems(spec, board) == []
            assert winning_lines(spec, board, demo.player) == (demo.pattern,)
            if spec.owner_feature is not None:
                assert winning_lines(spec, board, spec.opponent(demo.player).id) == ()
                counts = _counts(spec, board)
                own, other = spec.player(demo.player).owns, spec.opponent(demo.player).owns
                first = spec.players[0].id == demo.player
                assert counts[own] - counts[other] == (1 if first else 0)
            shown += 1
    assert shown >= 3


def test_the_semi_random_seed_that_showed_four_lines_shows_one() -> None:
    spec = game_spec("connect4")
    result = run_session("connect4", "semi-random", 3)
    demos = [e.demonstration for e in result.events if isinstance(e, DemonstrationObserved)]
    assert demos
    for demo in demos:
        assert winning_lines(spec, demo.board, demo.player) == (demo.pattern,)


@pytest.mark.parametrize("name", ["connect4", "tictactoe", "gobblet", "connect4-straight"])
def test_every_board_the_robot_shows_has_alternating_move_counts(name: str) -> None:
    """The issue counted 73 of 80 `best` boards with more than one disc of difference;
    now yellow (first to move) is never behind and never more than one ahead."""
    from showme.schema.notation import parse_board

    spec = game_spec(name)
    shown = 0
    for policy in ("best", "semi-random"):
        for seed in (1, 2):
            for exchange in run_session(name, policy, seed, max_turns=20).exchanges:
                for text in exchange.boards:
                    counts = _counts(spec, parse_board(spec, text))
                    lead = counts[spec.players[0].owns] - counts[spec.players[1].owns]
                    assert lead in (0, 1), (exchange.agent.formal, text)
                    shown += 1
    assert shown > 50


@pytest.mark.slow
@pytest.mark.parametrize(
    "name", [g for g in builtin_games() if game_spec(g).owner_feature is not None]
)
def test_a_filler_is_judged_where_it_stands_as_on_the_whole_board(name: str) -> None:
    """The filler search judges a piece added to a board that was the shown win alone
    only at the places through its cell (`_still_only_win`); on random such boards of
    every game of players' pieces, that says what `_only_win` of the whole board says.
    Every other board holds a true line of the player's but one cell, often the one the
    piece goes on."""
    spec = game_spec(name)
    rng = random.Random(f"fillers:{name}")
    codes = [c for c, _ in spec.supply]
    verdicts = {True: 0, False: 0}
    for index in range(600):
        player = rng.choice(spec.players).id
        own = [c for c in codes if spec.owner_of(c) == spec.player(player).owns]
        pieces = [
            (rng.randrange(spec.cells), rng.choice(codes))
            for _ in range(rng.randint(0, spec.cells // 2))
        ]
        missing = None
        if index % 2:
            line = [c for c, code in rng.choice(true_patterns(spec, player)) if "~" not in code]
            missing = line.pop(rng.randrange(len(line)))
            pieces = [p for p in pieces if p[0] != missing] + [(c, rng.choice(own)) for c in line]
        board = Board.from_pieces(spec, pieces)
        lines = winning_lines(spec, board, player)
        cells = lines[0] if lines else tuple(sorted({c for c, _ in pieces}))[:3]
        empty = [c for c in range(spec.cells) if not board.cells[c]]
        if not empty or not _only_win(spec, board, player, cells):
            continue
        if missing is not None and rng.random() < 0.7:
            cell, piece = missing, rng.choice(own)
        else:
            cell, piece = rng.choice(empty), rng.choice(codes)
        trial = board.place(cell, piece)
        expected = _only_win(spec, trial, player, cells)
        assert _still_only_win(spec, cell, held_cells(spec, trial)) == expected
        verdicts[expected] += 1
    assert min(verdicts.values()) >= 20, verdicts  # both verdicts are met

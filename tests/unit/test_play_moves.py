"""The robot's move rules agree with the referee's legality check, which shares no code
with them, on positions of every game; and every move of every game played is legal."""

from __future__ import annotations

import pytest

from showme.clients.referee.referee import play_game
from showme.clients.referee.reference import reference_predicate
from showme.clients.simulated.legality import move_problem
from showme.schema.board import Board
from showme.schema.game import builtin_games, game_spec
from showme.service.knowledge.draws import SeededDraws
from showme.service.play.players import RandomPlayer, SearchPlayer
from showme.service.play.position import NO_PIECE, MoveRules


def _board(rules: MoveRules, stacks: tuple[tuple[int, ...], ...]) -> Board:
    spec = rules.spec
    cells = tuple(tuple(rules.pieces[p] for p in stack) for stack in stacks)
    return Board(rows=spec.rows, cols=spec.cols, cells=cells)


@pytest.mark.slow
@pytest.mark.parametrize("game", builtin_games())
def test_generated_placements_are_exactly_the_legal_ones(game: str) -> None:
    spec = game_spec(game)
    rules = MoveRules(spec)
    truth = reference_predicate(spec, rules)
    draws = SeededDraws("moves-test", game)
    checked = 0
    for _ in range(6):
        pos = rules.initial()
        while True:
            moves = rules.moves(pos)
            board = _board(rules, pos.stacks)
            given = None if pos.given == NO_PIECE else rules.pieces[pos.given]
            placements = {(c, p) for c, p, _ in moves if c != NO_PIECE}
            pieces = [given] if spec.owner_feature is None else [c for c, _ in spec.supply]
            legal = {
                (cell, rules.pieces.index(code))
                for code in pieces
                if code is not None
                for cell in range(spec.cells)
                if move_problem(spec, board, pos.to_move, cell, code, given) is None
            }
            assert placements == legal, (game, pos.ply)
            checked += 1
            if not moves:
                break
            move = moves[draws.below(len(moves))]
            mover = pos.to_move
            pos = rules.play(pos, move)
            if truth.winner_after(pos, mover, move[0]) is not None:
                break
    assert checked > 30


@pytest.mark.slow
@pytest.mark.parametrize("game", builtin_games())
def test_every_move_of_a_searched_game_is_legal(game: str) -> None:
    spec = game_spec(game)
    rules = MoveRules(spec)
    truth = reference_predicate(spec, rules)
    depth = 1 if game == "quarto" else 2
    robot = SearchPlayer.of("robot", rules, truth, depth)
    for index in range(2):
        record = play_game(
            spec,
            robot,
            RandomPlayer("random", rules),
            robot_first=index == 0,
            robot_predicate=truth,
            seed=3,
            index=index,
        )
        assert record.illegal is None
        assert record.moves

"""Every demonstration is a position of play: supported, the move counts alternating as
in a game, and the shown win the only one on the board, for either player."""

import pytest

from showme.clients.simulated.rules import winning_lines
from showme.clients.simulated.sessions import run_session
from showme.schema.board import board_problems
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

"""Property-based: with a perfect teacher precision never drops below 1, and every board
the robot ever shows is physically valid for its game."""

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from showme.clients.evaluation.measure import knowledge_report
from showme.clients.evaluation.sessions import run_session
from showme.schema.board import board_problems
from showme.schema.events import DemonstrationObserved, TurnExchanged
from showme.schema.game import game_spec
from showme.schema.notation import parse_board
from showme.service.knowledge.learner import LearnerState, evolve

GAMES = st.sampled_from(["connect4", "tictactoe", "gobblet", "quarto"])
POLICIES = st.sampled_from(["best", "semi-random", "visual"])


@pytest.mark.slow
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(game=GAMES, policy=POLICIES, seed=st.integers(0, 10_000))
def test_perfect_teacher_keeps_precision_one_and_boards_valid(
    game: str, policy: str, seed: int
) -> None:
    spec = game_spec(game)
    max_turns = 12 if game == "quarto" else None
    result = run_session(game, policy, seed, max_turns=max_turns)
    state = LearnerState()
    for event in result.events:
        state = evolve(state, event)
        if isinstance(event, TurnExchanged):
            for text in event.boards:
                board = parse_board(spec, text)  # refuses an illegal board with its reason
                assert board_problems(spec, board) == [], event.agent.formal
            if state.rules:
                assert knowledge_report(state)["precision"] == 1.0, event.agent.formal
        if isinstance(event, DemonstrationObserved):
            assert board_problems(spec, event.demonstration.board) == []

"""A question about order shows play: whole legal games that end in the rule's pattern,
one per legal order of its own pieces, judged by the simulated teacher move by move. The
legality of every move is checked by `clients/simulated/legality.py`, which shares no
code with the robot's, and the number of orders is counted here independently."""

from __future__ import annotations

from itertools import permutations

import pytest

from showme.clients.simulated.legality import move_problem
from showme.clients.simulated.rules import is_win, sequence_holds
from showme.clients.simulated.sessions import run_session
from showme.clients.simulated.teacher import SimulatedTeacher
from showme.schema.acts import Question, RequestInfo
from showme.schema.board import Board
from showme.schema.functions import Permute
from showme.schema.game import GameSpec, game_spec
from showme.service.dialog.manager import decide_next_question
from showme.service.dialog.policies import FIXED_POLICIES
from showme.service.knowledge.learner import LearnerState, replay


def _orders(spec: GameSpec, cells: tuple[int, ...]) -> int:
    """Orders of the cells where no cell comes before the one under it (gravity)."""
    count = 0
    for order in permutations(cells):
        position = {cell: i for i, cell in enumerate(order)}
        below = [(c, c - spec.cols) for c in cells if c - spec.cols in position]
        count += not spec.gravity or all(position[u] < position[c] for c, u in below)
    return count


def _order_question(game: str, seed: int = 1) -> tuple[LearnerState, Question]:
    """The first question about order `best` asks in a session of `game`."""
    events = run_session(game, "best", seed).events
    for end in range(1, len(events) + 1):
        state = replay(events[:end])
        if state.status != "running" or not state.rules:
            continue
        question = decide_next_question(state, FIXED_POLICIES)
        act = question.act
        if isinstance(act, RequestInfo) and any(isinstance(f, Permute) for f in act.functions):
            return state, question
    raise AssertionError(f"no question about order in a {game} session")


@pytest.mark.parametrize("game", ["connect4", "tictactoe", "gobblet", "quarto", "gomoku"])
def test_the_order_question_shows_legal_games_in_every_legal_order(game: str) -> None:
    state, question = _order_question(game)
    spec = game_spec(game)
    rule = state.rule(question.act.rule)  # type: ignore[union-attr]
    cells = rule.base.cells
    assert question.sequences, "the question about order shows no play at all"
    expected = min(_orders(spec, cells), 24)
    assert len(question.sequences) == expected
    own_orders = set()
    first, second = spec.players[0].id, spec.players[1].id
    for moves in question.sequences:
        board = Board.empty(spec)
        for step, (cell, code) in enumerate(moves):
            mover = first if step % 2 == 0 else second
            given = code if spec.owner_feature is None else None
            problem = move_problem(spec, board, mover, cell, code, given)
            assert problem is None, (step, cell, code, problem)
            board = board.place(cell, code)
        assert moves[-1][0] in cells  # the pattern's last piece is the last move
        assert all(board.top(c) == code for c, code in rule.base.pieces)
        assert is_win(spec, board, rule.player)
        own_orders.add(tuple(c for c, _ in moves if c in cells))
    assert len(own_orders) == len(question.sequences)  # each a different order of the pattern


def test_a_vertical_line_has_one_order_and_a_row_twenty_four() -> None:
    from showme.service.knowledge.geometry import pattern_from
    from showme.service.knowledge.sequences import order_sequences

    column = pattern_from([(c, "Y") for c in (3, 10, 17, 24)])
    row = pattern_from([(c, "Y") for c in (1, 2, 3, 4)])
    assert len(order_sequences("connect4", column, 1)) == 1
    assert len(order_sequences("connect4", row, 1)) == 24


def test_the_teacher_judges_the_games_shown_not_only_the_board() -> None:
    """A game that completes the line before its last move claims something false: the
    oracle says no, though the board it ends in is a win."""
    _, question = _order_question("tictactoe")
    spec = game_spec("tictactoe")
    teacher = SimulatedTeacher(spec)
    assert teacher.judge(question)
    # X: 0, 4, 8 win; X plays 0, 4, 8 and only then a last X elsewhere: a win before the end
    early = ((0, "X"), (1, "O"), (4, "X"), (2, "O"), (8, "X"), (5, "O"), (7, "X"))
    assert not sequence_holds(spec, early, 1)
    lying = question.model_copy(update={"sequences": (*question.sequences, early)})
    assert not teacher.judge(lying)

"""The gap kind: "Do the gaps between my four discs matter for this win?", asked of a
line shown with a gap (a count rule: four of one player's discs in one column, touching
or not), never of a line shown touching; what the teacher says of it changes what the
robot recognises.

The teacher answers from a true rule written in this file: a win is four yellow discs in
one column, anywhere in it (the count rule), or, for the other teacher, exactly two,
a gap of one, and two (X X _ X X) up a column."""

from __future__ import annotations

from collections.abc import Callable

from showme.schema.acts import (
    Affirm,
    Demonstration,
    Finish,
    Inform,
    Negate,
    Question,
    RequestInfo,
    RequestNewWinCondition,
    RequestOtherPlayer,
    Start,
    TeacherAct,
    TeacherFinish,
    TeacherStart,
)
from showme.schema.board import Board
from showme.schema.functions import Rotate, Spread, Translate
from showme.schema.game import game_spec
from showme.service.dialog.manager import decide_answer, decide_next_question
from showme.service.dialog.nl import choices, robot_says
from showme.service.dialog.policies import FIXED_POLICIES
from showme.service.knowledge.beliefs import believed, denied
from showme.service.knowledge.denotation import denote
from showme.service.knowledge.geometry import pattern_from, spread
from showme.service.knowledge.learner import LearnerState, evolve
from showme.service.knowledge.realize import realize
from showme.service.knowledge.showing import shows_a_board

GAME = "connect4"
SPEC = game_spec(GAME)
Rule = Callable[[Board], bool]


def _columns(board: Board) -> list[list[int]]:
    """Per column, the rows holding a yellow disc."""
    return [
        [r for r in range(SPEC.rows) if board.top(r * SPEC.cols + c) == "Y"]
        for c in range(SPEC.cols)
    ]


def four_in_a_column(board: Board) -> bool:
    return any(len(rows) >= 4 for rows in _columns(board))


def two_gap_two(board: Board) -> bool:
    return any(all(r + k in rows for k in (0, 1, 3, 4)) for rows in _columns(board) for r in rows)


class RuleTeacher:
    def __init__(self, wins: Rule, shown: Demonstration) -> None:
        self.wins, self.shown, self.demonstrated = wins, shown, False

    def reply(self, question: Question) -> TeacherAct:
        act = question.act
        if isinstance(act, Start):
            return TeacherStart()
        if isinstance(act, Finish):
            return TeacherFinish()
        if isinstance(act, RequestNewWinCondition):
            if self.demonstrated:
                return Negate()
            self.demonstrated = True
            return Inform(demonstration=self.shown)
        assert isinstance(act, RequestInfo | RequestOtherPlayer)
        wins = [self.wins(board) for board in question.boards]
        truth = {"all": all(wins), "none": not any(wins)}.get(question.claim, not all(wins))
        if getattr(act, "win_value", None) is None:
            return Inform(value=truth)
        return Affirm() if truth else Negate()


def _teach(teacher: RuleTeacher) -> tuple[LearnerState, list[str]]:
    state = LearnerState(game=GAME, policy="best", seed=0)
    asked: list[str] = []
    for _ in range(60):
        question = decide_next_question(state, FIXED_POLICIES)
        asked.append(question.act.formal())
        for event in decide_answer(state, question, teacher.reply(question)):
            state = evolve(state, event)
        if isinstance(question.act, Finish):
            break
    return state, asked


def _shown(yellow: list[int], red: list[int]) -> Demonstration:
    pieces = [(c, "Y") for c in yellow] + [(c, "R") for c in red]
    board = Board.from_pieces(SPEC, pieces)
    return Demonstration(board=board, pattern=tuple(sorted(yellow)))


# Column 3, bottom up: yellow, yellow, red, yellow, yellow.
GAPPED = _shown([3, 10, 24, 31], red=[17, 0, 6])


def _cells_seen(state: LearnerState) -> set[tuple[int, ...]]:
    return {
        tuple(sorted(c for c, code in p if not code.startswith("~"))) for p in state.recognised()
    }


def test_a_line_is_spread_along_itself_in_order() -> None:
    column = pattern_from([(3, "Y"), (10, "Y"), (24, "Y"), (31, "Y")])
    spreads = spread(column, SPEC.rows, SPEC.cols)
    assert len(spreads) == 14  # six cells choose four, but the shown one
    assert all(len({c % SPEC.cols for c in m.cells}) == 1 for m in spreads)
    assert spread(pattern_from([(2, "Y"), (3, "Y"), (9, "Y"), (16, "Y")]), 6, 7) == []


def test_the_question_says_whether_the_gaps_matter_and_no_affirms() -> None:
    act = RequestInfo(player=1, rule=1, functions=(Spread(),))
    assert (
        robot_says(SPEC, act, count=4) == "Do the gaps between my four discs matter for this win?"
    )
    yes, no = choices(SPEC, Question(act=act, claim="all"))
    assert not yes.affirms and no.affirms


def test_four_anywhere_in_a_column_and_two_gap_two_end_in_different_beliefs() -> None:
    count_state, count_asked = _teach(RuleTeacher(four_in_a_column, GAPPED))
    exact_state, exact_asked = _teach(RuleTeacher(two_gap_two, GAPPED))
    assert any("Spread()" in formal for formal in count_asked)
    assert "RequestInfo(1, Spread(), WinValue=None)" in exact_asked
    (count_rule,) = count_state.rules
    (exact_rule,) = exact_state.rules
    assert believed(count_rule.belief("spread", "All"))
    assert denied(exact_rule.belief("spread", "All"))
    touching = (3, 10, 17, 24)  # four up column 3 from the bottom, no gap
    assert touching in _cells_seen(count_state)
    assert touching not in _cells_seen(exact_state)
    for state, wins in ((count_state, four_in_a_column), (exact_state, two_gap_two)):
        for cells in _cells_seen(state):
            assert wins(Board.from_pieces(SPEC, [(c, "Y") for c in cells])), cells


def test_a_line_shown_touching_is_never_asked_about_gaps() -> None:
    shown = _shown([1, 2, 3, 4], red=[0, 5, 6])
    state, asked = _teach(RuleTeacher(four_in_a_column, shown))
    assert state.rules and not any("Spread" in formal for formal in asked)


def test_whether_a_spread_shows_a_board_agrees_with_its_full_denotation() -> None:
    """`showing`'s lazy search and the full denotation say the same of every question
    with a spread, at every state of both dialogs."""
    for wins in (four_in_a_column, two_gap_two):
        teacher, checked = RuleTeacher(wins, GAPPED), 0
        state = LearnerState(game=GAME, policy="best", seed=0)
        for _ in range(40):
            question = decide_next_question(state, FIXED_POLICIES)
            for event in decide_answer(state, question, teacher.reply(question)):
                state = evolve(state, event)
            rule = state.current_rule
            if isinstance(question.act, Finish):
                break
            if rule is None:
                continue
            for functions in ((Spread(),), (Translate(), Spread()), (Rotate(), Spread())):
                act = RequestInfo(player=1, rule=rule.id, functions=functions)
                boards = denote(state, act)[0]
                base = realize(SPEC, rule.base.pieces)
                full = bool(boards) and not (len(boards) == 1 and boards[0] == base)
                assert shows_a_board(state, act, other_than_base=True) == full, functions
                checked += 1
        assert checked

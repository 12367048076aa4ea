"""The mirror image kind: "If I flip it over, do I still win?", asked of a shape whose
mirror image no turn makes (an L, an S), never of a line or a square, and what the
teacher says of it changes what the robot recognises.

The teacher here answers from a true rule written in this file: a set of shapes (cells
as (row, column) offsets), a win wherever one of them lies wholly under the player's
discs. It shares nothing with the learner's geometry."""

from __future__ import annotations

from showme.clients.presentation.display import belief_meaning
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
from showme.schema.events import BeliefValue
from showme.schema.functions import Mirror, Rotate, Translate
from showme.schema.game import game_spec
from showme.service.dialog.manager import decide_answer, decide_next_question
from showme.service.dialog.nl import robot_says
from showme.service.dialog.policies import FIXED_POLICIES
from showme.service.knowledge.beliefs import believed, denied
from showme.service.knowledge.denotation import denote
from showme.service.knowledge.extension import flips_to_new_shape
from showme.service.knowledge.geometry import mirror, pattern_from
from showme.service.knowledge.learner import LearnerState, evolve
from showme.service.knowledge.realize import realize
from showme.service.knowledge.report import belief_report
from showme.service.knowledge.rules import Rule
from showme.service.knowledge.showing import shows_a_board
from showme.service.knowledge.tree import knowledge_tree, tree_text

GAME = "connect4"
SPEC = game_spec(GAME)
Shape = frozenset[tuple[int, int]]


def _normal(cells: set[tuple[int, int]]) -> Shape:
    low_r = min(r for r, _ in cells)
    low_c = min(c for _, c in cells)
    return frozenset((r - low_r, c - low_c) for r, c in cells)


def _quarter_turns(shape: Shape) -> set[Shape]:
    found, turned = set(), set(shape)
    for _ in range(4):
        found.add(_normal(turned))
        turned = {(c, -r) for r, c in turned}
    return found


def _flipped(shape: Shape) -> Shape:
    return _normal({(r, -c) for r, c in shape})


L = _normal({(0, 0), (0, 1), (1, 0), (2, 0)})
S = _normal({(0, 0), (0, 1), (1, 1), (1, 2)})
Z = _flipped(S)
L_EVERY_FORM = _quarter_turns(L) | _quarter_turns(_flipped(L))
S_NOT_Z = _quarter_turns(S)


def _wins(board: Board, forms: set[Shape]) -> bool:
    """The true rule: some form lies wholly under yellow discs (the top of each cell)."""
    mine = {divmod(cell, SPEC.cols) for cell, piece in board.tops().items() if piece == "Y"}
    for form in forms:
        for row in range(SPEC.rows):
            for col in range(SPEC.cols):
                if all((row + r, col + c) in mine for r, c in form):
                    return True
    return False


class ShapeTeacher:
    """Shows one demonstration, then says there is no other way to win; judges every
    yes/no question's boards by the claim, with the true rule above."""

    def __init__(self, forms: set[Shape], demonstration: Demonstration) -> None:
        self.forms, self.shown = forms, demonstration
        self.demonstrated = False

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
        wins = [_wins(board, self.forms) for board in question.boards]
        truth = {"all": all(wins), "none": not any(wins)}.get(question.claim, not all(wins))
        if getattr(act, "win_value", None) is None:
            return Inform(value=truth)
        return Affirm() if truth else Negate()


def _demonstration(cells: list[int], supports: list[int]) -> Demonstration:
    pieces = [(c, "Y") for c in cells] + [(c, "R") for c in supports]
    return Demonstration(board=Board.from_pieces(SPEC, pieces), pattern=tuple(sorted(cells)))


def _teach(teacher: ShapeTeacher) -> tuple[LearnerState, list[str]]:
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


def _cells(shape: Shape, row: int, col: int) -> tuple[int, ...]:
    return tuple(sorted((row + r) * SPEC.cols + col + c for r, c in shape))


def _recognised_cells(state: LearnerState) -> set[tuple[int, ...]]:
    return {
        tuple(sorted(cell for cell, code in p if not code.startswith("~")))
        for p in state.recognised()
    }


# The L up column 2 with its foot to the right; the S on the bottom row from column 2,
# its upper half resting on column 3 and on a red disc in column 4.
L_SHOWN = _demonstration([2, 3, 9, 16], supports=[4, 5, 6])
S_SHOWN = _demonstration([2, 3, 10, 11], supports=[4, 5, 6])


def test_a_shape_is_flipped_in_the_column_of_its_pivot() -> None:
    base = pattern_from([(2, "Y"), (3, "Y"), (9, "Y"), (16, "Y")])
    flipped = mirror(base, SPEC.rows, SPEC.cols)
    assert flipped is not None and flipped.pivot == base.pivot
    assert flipped.cells == (1, 2, 9, 16)
    assert mirror(flipped, SPEC.rows, SPEC.cols) == base
    off = pattern_from([(0, "Y"), (1, "Y"), (7, "Y"), (14, "Y")])
    assert mirror(off, SPEC.rows, SPEC.cols) is None  # column -1


def test_only_a_shape_that_its_turns_do_not_flip_is_asked_about() -> None:
    def asks(shape: Shape) -> bool:
        cells = _cells(shape, 1, 2)
        return flips_to_new_shape(cells, min(cells), SPEC.cols)

    line, column = _normal({(0, i) for i in range(4)}), _normal({(i, 0) for i in range(4)})
    diagonal, square = (
        _normal({(i, i) for i in range(4)}),
        _normal({(0, 0), (0, 1), (1, 0), (1, 1)}),
    )
    tee = _normal({(0, 0), (0, 1), (0, 2), (1, 1)})
    assert not any(asks(s) for s in (line, column, diagonal, square, tee))
    assert asks(L) and asks(S) and asks(Z)


def test_the_question_in_words() -> None:
    act = RequestInfo(player=1, rule=1, functions=(Mirror(),))
    assert robot_says(SPEC, act, count=4) == "If I flip my four discs over, do I still win?"


def test_s_without_z_and_l_in_every_form_end_in_different_beliefs() -> None:
    l_state, l_asked = _teach(ShapeTeacher(L_EVERY_FORM, L_SHOWN))
    s_state, s_asked = _teach(ShapeTeacher(S_NOT_Z, S_SHOWN))
    assert any("Mirror()" in formal for formal in l_asked)
    assert any("Mirror()" in formal for formal in s_asked)
    (l_rule,) = l_state.rules
    (s_rule,) = s_state.rules
    assert believed(l_rule.belief("mirror", "All"))
    assert denied(s_rule.belief("mirror", "All"))
    # What the beliefs make the robot recognise: the L flipped over (a J), anywhere it
    # was believed to move; never a Z.
    l_seen, s_seen = _recognised_cells(l_state), _recognised_cells(s_state)
    assert _cells(_flipped(L), 0, 1) in l_seen
    assert not any(_cells(Z, r, c) in s_seen for r in range(SPEC.rows) for c in range(SPEC.cols))
    # Everything recognised is a win by the true rule (no false generalisation).
    for seen, forms in ((l_seen, L_EVERY_FORM), (s_seen, S_NOT_Z)):
        for cells in seen:
            assert _wins(Board.from_pieces(SPEC, [(c, "Y") for c in cells]), forms), cells


def test_a_flip_believed_is_in_the_tree_and_the_summary() -> None:
    """Believed to flip but not to move: the tree's specific paths name the flip, and
    the knowledge summary says what the belief means."""
    base = pattern_from([(2, "Y"), (3, "Y"), (9, "Y"), (16, "Y")])
    yes = BeliefValue(p=1.0, confidence=1.0, yes=1)
    rule = Rule(id=1, player=1, base=base, beliefs={("mirror", "All"): yes})
    state = LearnerState(game=GAME, rules=(rule,))
    branches = knowledge_tree(state)["root"]["branches"]
    assert [b["via"] for b in branches] == ["Mirror()", "demonstrated"]
    assert "Mirror()" in tree_text(knowledge_tree(state))
    vectors = belief_report(state)[0]["vectors"]
    assert vectors["mirror"] == {"None": 0.0, "All": 1.0}
    assert belief_meaning("mirror", vectors["mirror"]) == "wins flipped over (its mirror image)"


def test_a_line_is_never_asked_about_its_mirror_image() -> None:
    row = _normal({(0, i) for i in range(4)})
    state, asked = _teach(
        ShapeTeacher(
            {row, _normal({(i, 0) for i in range(4)})},
            _demonstration([1, 2, 3, 4], supports=[0, 5, 6]),
        )
    )
    assert state.rules and not any("Mirror" in formal for formal in asked)


def test_whether_a_flip_shows_a_board_agrees_with_its_full_denotation() -> None:
    """`showing`'s lazy search and the full denotation say the same of every question
    with a flip, at every state of the two dialogs (an L near the edge flips off it)."""
    near_edge = _demonstration([0, 1, 7, 14], supports=[4, 5, 6])
    for forms, shown in ((L_EVERY_FORM, L_SHOWN), (S_NOT_Z, S_SHOWN), (L_EVERY_FORM, near_edge)):
        teacher, checked = ShapeTeacher(forms, shown), 0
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
            for functions in ((Mirror(),), (Translate(), Mirror()), (Rotate(), Mirror())):
                act = RequestInfo(player=1, rule=rule.id, functions=functions)
                boards = denote(state, act)[0]
                base = realize(SPEC, rule.base.pieces)
                full = bool(boards) and not (len(boards) == 1 and boards[0] == base)
                assert shows_a_board(state, act, other_than_base=True) == full, functions
                checked += 1
        assert checked

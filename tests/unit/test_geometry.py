import random

import pytest

from showme.schema.game import CONNECT4, TICTACTOE
from showme.service.knowledge.extension import Moves, _fixpoint, closure
from showme.service.knowledge.geometry import (
    Pattern,
    angles_for,
    offsets,
    pattern_from,
    rotate,
    rotate_offset,
    translate,
)

ROWS, COLS = CONNECT4.rows, CONNECT4.cols
VERTICAL_LAST_COLUMN = pattern_from([(6, "Y"), (13, "Y"), (20, "Y"), (27, "Y")])


def test_pivot_is_lowest_then_leftmost_disc() -> None:
    assert VERTICAL_LAST_COLUMN.pivot == 6
    assert pattern_from([(9, "Y"), (8, "Y"), (15, "Y")]).pivot == 8


def test_rotation_walks_king_directions_counter_clockwise() -> None:
    assert rotate_offset(1, 0, 45) == (1, -1)  # up -> up-left
    assert rotate_offset(1, 0, 90) == (0, -1)  # up -> left
    assert rotate_offset(1, 0, -45) == (1, 1)  # up -> up-right
    assert rotate_offset(3, 0, 180) == (-3, 0)
    for d in [(1, 2), (-2, 3), (0, 3)]:
        assert rotate_offset(*rotate_offset(*d, 90), -90) == d


def test_vertical_in_last_column_turns_only_to_anti_diagonal_and_horizontal() -> None:
    valid = {}
    for angle in (45, 90, 135, 180, -45, -90, -135):
        turned = rotate(VERTICAL_LAST_COLUMN, angle, ROWS, COLS)
        if turned is not None:
            valid[angle] = turned.cells
    assert valid == {45: (6, 12, 18, 24), 90: (3, 4, 5, 6)}


def test_translate_moves_pivot_and_refuses_leaving_the_board() -> None:
    row = pattern_from([(1, "Y"), (2, "Y"), (3, "Y"), (4, "Y")])
    moved = translate(row, (2, -1), ROWS, COLS)
    assert moved is not None and moved.cells == (14, 15, 16, 17) and moved.pivot == 14
    assert translate(row, (0, 3), ROWS, COLS) is None
    assert len(offsets(row, ROWS, COLS)) == 6 * 4 - 1


def test_closure_of_a_line_under_both_moves_is_every_line() -> None:
    row = pattern_from([(1, "Y"), (2, "Y"), (3, "Y"), (4, "Y")])
    both = closure(row, Moves(translate_all=True, rotate_all=True), ROWS, COLS)
    assert len({m.cells for m in both}) == 69
    rotating = closure(VERTICAL_LAST_COLUMN, Moves(rotate_all=True), ROWS, COLS)
    assert {m.cells for m in rotating} == {(6, 13, 20, 27), (6, 12, 18, 24), (3, 4, 5, 6)}
    diagonal = pattern_from([(0, "X"), (4, "X"), (8, "X")])
    tic = closure(diagonal, Moves(translate_all=True, rotate_all=True), 3, 3)
    assert len({m.cells for m in tic}) == 8 == TICTACTOE.rows + TICTACTOE.cols + 2


@pytest.mark.slow
def test_a_closure_under_translate_all_is_its_shapes_whatever_the_place() -> None:
    """`closure` works a Translate(All) closure out once per shape; it must be the very
    fixpoint of the base wherever the base stands, on every board size."""
    rng = random.Random(5)
    every = [
        Moves(translate_all=True),
        Moves(translate_all=True, rotate_all=True),
        Moves(translate_all=True, angles=frozenset({90, -45})),
        Moves(translate_all=True, offsets=frozenset({(0, 1)}), rotate_all=True),
    ]
    for rows, cols in [(6, 7), (4, 4), (3, 3), (5, 5)]:
        for size in (1, 2, 3, 4):
            for _ in range(40):
                cells = rng.sample(range(rows * cols), size)
                base = pattern_from([(c, rng.choice("XO")) for c in cells])
                for moves in every:
                    assert closure(base, moves, rows, cols) == _fixpoint(base, moves, rows, cols)


@pytest.mark.slow
def test_the_turned_only_closure_is_the_fixpoint_of_its_turns() -> None:
    """`closure` under Rotate(All) alone (angles besides) stops after one round of turns;
    on random patterns of every game's board, pivots on and off their lowest cell, that is
    the fixpoint `_fixpoint` works out in full."""
    from showme.schema.game import builtin_games, game_spec
    from showme.service.knowledge.geometry import Pattern

    turned = 0
    for name in builtin_games():
        spec = game_spec(name)
        rng = random.Random(f"turns:{name}")
        for _ in range(200):
            cells = rng.sample(range(spec.cells), rng.randint(1, 5))
            pivot = min(cells) if rng.random() < 0.7 else rng.choice(cells)
            base = Pattern(pivot=pivot, pieces=frozenset((c, "X") for c in cells))
            for moves in (Moves(rotate_all=True), Moves(rotate_all=True, angles=frozenset({90}))):
                found = closure(base, moves, spec.rows, spec.cols)
                assert found == _fixpoint(base, moves, spec.rows, spec.cols)
                turned += len(found) > 2
    assert turned > 100  # many patterns turn more than once on the board


def _shape(*cells: tuple[int, int]) -> Pattern:
    return pattern_from([(r * COLS + c, "Y") for r, c in cells])


def test_a_shape_turns_by_the_turns_that_keep_it_a_rigid_copy() -> None:
    """Lines (touching or not), one piece and the 2x2 square turn by eighths, as the
    paper's lines do; an L, an S and the corners of a square by quarter turns only, and
    each quarter turn is the rigid one: the same cells at the same distances."""
    eighths = {45, 90, 135, 180, -45, -90, -135}
    for straight in (
        _shape((0, 0), (0, 1), (0, 2), (0, 3)),
        _shape((0, 0), (2, 0), (3, 0)),
        _shape((0, 3), (1, 2), (2, 1)),
        _shape((2, 2)),
        _shape((0, 0), (0, 1), (1, 0), (1, 1)),
    ):
        assert set(angles_for(straight, COLS)) == eighths
    el = _shape((2, 2), (3, 2), (4, 2), (2, 3))
    s_shape = _shape((2, 2), (2, 3), (3, 3), (3, 4))
    corners = _shape((2, 2), (2, 4), (4, 2), (4, 4))
    for shape in (el, s_shape, corners):
        assert set(angles_for(shape, COLS)) == {90, 180, -90}
        assert rotate(shape, 45, ROWS, COLS) is None
        assert rotate(shape, -135, ROWS, COLS) is None

        def gaps(cells: tuple[int, ...]) -> list[int]:
            coords = [divmod(c, COLS) for c in cells]
            return sorted((a - c) ** 2 + (b - d) ** 2 for a, b in coords for c, d in coords)

        for angle in (90, 180, -90):
            turned = rotate(shape, angle, ROWS, COLS)
            assert turned is not None and gaps(turned.cells) == gaps(shape.cells)
    # An L turned a quarter anticlockwise about its corner: the foot points up.
    turned_el = rotate(el, 90, ROWS, COLS)
    assert turned_el is not None
    assert {divmod(c, COLS) for c in turned_el.cells} == {(2, 2), (2, 1), (2, 0), (3, 2)}

"""Pure parts of robotd: random legal boards, the flat diagram, the hole layout."""

from __future__ import annotations

import numpy as np

from showme.robotd import geometry as g
from showme.robotd.bench import fill_order, random_board
from showme.robotd.perception import hole_centre_px, rectified_size
from showme.robotd.synthesis import diagram_image, diagram_text
from showme.schema.board import board_problems
from showme.schema.game import CONNECT4
from showme.schema.notation import parse_board


def test_random_boards_are_legal_and_span_empty_to_nearly_full() -> None:
    rng = np.random.default_rng(0)
    sizes = set()
    for _ in range(300):
        board = random_board(rng)
        assert board_problems(CONNECT4, board) == []
        counts = board.piece_count()
        assert 0 <= counts["Y"] - counts["R"] <= 1
        sizes.add(sum(counts.values()))
    assert min(sizes) <= 2 and max(sizes) >= 39


def test_a_fill_order_puts_six_discs_in_every_column() -> None:
    order = fill_order(np.random.default_rng(1))
    assert sorted(order) == [c for c in range(7) for _ in range(6)]


def test_the_diagram_shows_row_0_at_the_bottom() -> None:
    board = parse_board(CONNECT4, "Y.....R/......./......./......./......./.......")
    image = diagram_image(board, cell_px=60)
    margin = 15
    bottom_left = image[margin + 5 * 60 + 30, margin + 30]
    bottom_right = image[margin + 5 * 60 + 30, margin + 6 * 60 + 30]
    assert tuple(bottom_left) == (20, 210, 250)  # yellow, in BGR
    assert tuple(bottom_right) == (30, 30, 210)  # red
    lines = diagram_text(board).splitlines()
    assert len(lines) == 7 and "yellow" in lines[5] and "yellow" not in lines[0]


def test_holes_lie_inside_the_rectified_frame() -> None:
    width, height = rectified_size()
    for row in range(g.ROWS):
        for col in range(g.COLS):
            x, y = hole_centre_px(row, col)
            r = g.HOLE_RADIUS * 1000
            assert r <= x <= width - r and r <= y <= height - r
    assert hole_centre_px(0, 0)[1] > hole_centre_px(5, 0)[1]  # row 0 is at the bottom

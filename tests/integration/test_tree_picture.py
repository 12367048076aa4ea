"""The learned tree's picture: each game's own board, and labels that never overlap,
measured with a real font (matplotlib's DejaVu Sans), not with the estimate the drawing
lays its columns out by."""

from __future__ import annotations

import itertools
import re

import pytest
from matplotlib.font_manager import FontProperties
from matplotlib.textpath import TextPath

from showme.clients.evaluation.sessions import run_session
from showme.clients.presentation.pictures import tree_svg
from showme.service.knowledge.tree import knowledge_tree

FONT = FontProperties(family="DejaVu Sans")
TEXT = re.compile(
    r'<text x="([\d.]+)" y="([\d.]+)" font-size="(\d+)"[^>]*text-anchor="middle"[^>]*>([^<]*)<'
)


def _boxes(svg: str) -> list[tuple[float, float, float, float, str]]:
    boxes = []
    for x, y, size, text in TEXT.findall(svg):
        extents = TextPath((0, 0), text, size=float(size), prop=FONT).get_extents()
        half = extents.width / 2
        top = float(y) - float(size)
        boxes.append((float(x) - half, top, float(x) + half, float(y) + 0.25 * float(size), text))
    return boxes


def _picture(game: str) -> str:
    state = run_session(game, "best", 0).state
    return tree_svg(state.spec, knowledge_tree(state))


@pytest.mark.parametrize("game", ["connect4", "tictactoe", "quarto", "gobblet", "connect5"])
def test_no_two_labels_overlap(game: str) -> None:
    boxes = _boxes(_picture(game))
    assert len(boxes) > 3
    for a, b in itertools.combinations(boxes, 2):
        apart = a[2] <= b[0] or b[2] <= a[0] or a[3] <= b[1] or b[3] <= a[1]
        assert apart, f"{a[4]!r} overlaps {b[4]!r}"


def test_each_game_is_drawn_in_its_own_look() -> None:
    connect4, quarto = _picture("connect4"), _picture("quarto")
    assert 'fill="#1e3a8a"' in connect4  # Connect Four's blue board with its holes
    assert 'fill="#1e3a8a"' not in quarto and 'fill="#d6b98c"' in quarto  # Quarto's wood
    assert "<rect x=" in quarto.split("</text>", 1)[1]  # square pieces among the round

"""Both players are told apart on a terminal without colour (NO_COLOR, or output piped):
the pieces are drawn by their letters there, and as coloured discs where colour shows."""

import re
from io import StringIO

from rich.console import Console

from showme.clients.presentation.display import board_text
from showme.schema.board import Board
from showme.schema.game import game_spec


def _shown(console: Console, game: str, cells: dict[int, str]) -> str:
    spec = game_spec(game)
    stacks = [(cells[c],) if c in cells else () for c in range(spec.rows * spec.cols)]
    console.print(board_text(spec, Board(rows=spec.rows, cols=spec.cols, cells=stacks)))
    assert isinstance(console.file, StringIO)
    return re.sub(r"\x1b\[[0-9;]*m", "", console.file.getvalue())  # styles, not text


def test_discs_without_colour_are_letters() -> None:
    piped = Console(file=StringIO(), color_system=None, width=80)
    shown = _shown(piped, "connect4", {0: "Y", 1: "R"})
    assert "●" not in shown
    assert shown.splitlines()[5].split()[1:3] == ["Y", "R"]
    no_color = Console(file=StringIO(), force_terminal=True, no_color=True, width=80)
    assert " Y  R " in _shown(no_color, "connect4", {0: "Y", 1: "R"})


def test_discs_in_colour_are_discs() -> None:
    coloured = Console(file=StringIO(), force_terminal=True, color_system="standard", width=80)
    shown = _shown(coloured, "connect4", {0: "Y", 1: "R"})
    assert shown.count("●") == 2 and " Y " not in shown


def test_gobblet_sizes_without_colour_say_whose() -> None:
    piped = Console(file=StringIO(), color_system=None, width=80)
    shown = _shown(piped, "gobblet", {0: "B3", 1: "O3"})
    assert "Bl" in shown and "Ol" in shown

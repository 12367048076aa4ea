"""Every shape a game file can write, its placements counted twice: by the true rules'
enumeration (`clients/simulated/rules.py`) and by a brute force written here from the
file's raw `[rules]` table alone (pairs of cells for a line, every rigid motion at every
anchor cell for a shape, every set of cells for a count), for every shipped game; and the
one-line refusals of shapes a board cannot hold."""

import re
import tomllib
from itertools import combinations, product
from pathlib import Path
from typing import Any

import pytest

from showme.clients.cli import main
from showme.clients.simulated.rules import game_lines, game_places
from showme.clients.simulated.true_rules import read_true_rules, true_rules
from showme.schema.game import builtin_games, game_path, game_spec
from showme.schema.game_file import GameFileError, load_spec

STEP = {"horizontal": (0, 1), "vertical": (1, 0), "diagonal": (1, 1), "antidiagonal": (1, -1)}
ALL = ["horizontal", "vertical", "diagonal", "antidiagonal"]

#: The eight rigid motions of the square grid, as (row, col) -> matrix product:
#: quarter turns k = 0..3 anticlockwise, then the same after a left-right flip.
TURNS = [((1, 0), (0, 1)), ((0, 1), (-1, 0)), ((-1, 0), (0, -1)), ((0, -1), (1, 0))]
FLIP = ((1, 0), (0, -1))


def _apply(matrix: tuple[tuple[int, int], ...], r: int, c: int) -> tuple[int, int]:
    return matrix[0][0] * r + matrix[0][1] * c, matrix[1][0] * r + matrix[1][1] * c


def _line(rows: int, cols: int, length: int, directions: list[str]) -> set[frozenset[int]]:
    """Every pair of cells that can be a line's two ends, and the cells between them."""
    found = set()
    every = [(r, c) for r in range(rows) for c in range(cols)]
    for (r1, c1), (r2, c2) in product(every, every):
        for direction in directions:
            dr, dc = STEP[direction]
            if (r2 - r1, c2 - c1) == ((length - 1) * dr, (length - 1) * dc):
                found.add(frozenset((r1 + i * dr) * cols + c1 + i * dc for i in range(length)))
    return found


def _rigid(
    rows: int, cols: int, cells: list[tuple[int, int]], rotate: str, mirror: bool
) -> set[frozenset[int]]:
    """Every allowed rigid motion of the cells, its first cell put on every cell."""
    steps = {"none": [0], "half": [0, 2], "quarter": [0, 1, 2, 3]}[rotate]
    motions: list[Any] = []
    for k in steps:
        motions.append(lambda r, c, k=k: _apply(TURNS[k], r, c))
        if mirror:
            motions.append(lambda r, c, k=k: _apply(TURNS[k], *_apply(FLIP, r, c)))
    found = set()
    for motion in motions:
        image = [motion(r, c) for r, c in cells]
        for anchor_r, anchor_c in product(range(rows), range(cols)):
            placed = [(anchor_r + r - image[0][0], anchor_c + c - image[0][1]) for r, c in image]
            if all(0 <= r < rows and 0 <= c < cols for r, c in placed):
                found.add(frozenset(r * cols + c for r, c in placed))
    return found


def _count(rows: int, cols: int, length: int, directions: list[str]) -> set[frozenset[int]]:
    """Every set of `length` cells all in one row, column or diagonal of those allowed."""
    same = {
        "horizontal": lambda r, c: r,
        "vertical": lambda r, c: c,
        "diagonal": lambda r, c: r - c,
        "antidiagonal": lambda r, c: r + c,
    }
    found = set()
    for chosen in combinations(range(rows * cols), length):
        where = [divmod(cell, cols) for cell in chosen]
        if any(len({same[d](r, c) for r, c in where}) == 1 for d in directions):
            found.add(frozenset(chosen))
    return found


def brute_force(rows: int, cols: int, win: dict[str, Any]) -> set[frozenset[int]]:
    shape = win.get("shape", "line")
    if shape == "line":
        return _line(rows, cols, win["length"], win.get("directions", ALL))
    if shape == "square":
        side = range(win["length"])
        return _rigid(rows, cols, [(r, c) for r in side for c in side], "quarter", True)
    if shape == "cells":
        cells = [(r, c) for r, c in win["cells"]]
        return _rigid(rows, cols, cells, win.get("rotate", "none"), win.get("mirror", False))
    assert shape == "count"
    return _count(rows, cols, win["length"], win.get("directions", ALL))


@pytest.mark.parametrize("name", builtin_games())
def test_the_true_placements_are_those_of_a_brute_force(name: str) -> None:
    spec = game_spec(name)
    wins = tomllib.loads(game_path(name).read_text())["rules"]["wins"]
    expected: set[frozenset[int]] = set()
    for index, raw in enumerate(wins):
        plain = brute_force(spec.rows, spec.cols, raw)
        win = true_rules(spec).wins[index]
        enumerated = {frozenset(p.cells) for w, p in game_places(spec) if w is win}
        assert enumerated == plain, (index, len(enumerated), len(plain))
        expected |= plain
    assert len(game_lines(spec)) == len(expected)


def test_the_new_shapes_count_what_their_rules_say() -> None:
    """By hand: an L has 8 forms, 4 of 2x3 and 4 of 3x2 (25 and 24 places on 6x7); an S
    turned has 2 (no Z); four in a column, any 4 of 6 cells in 7 columns; the corners of
    a 3x3 square on 5x5, 9; squares, 69 lines and 30 squares."""
    counts = {name: len(game_lines(game_spec(name))) for name in builtin_games()}
    assert counts["connect4-l"] == 4 * 25 + 4 * 24
    assert counts["connect4-s"] == 25 + 24
    assert counts["connect4-column"] == 15 * 7
    assert counts["corners"] == 9
    assert counts["connect4-squares"] == 69 + 30


def _rules_file(
    tmp_path: Path, rules: str, board: str = "rows = 6\ncols = 7\ngravity = true"
) -> Path:
    text = game_path("connect4").read_text()
    head = text[: text.index("[rules]")]
    head = head.replace("rows = 6\ncols = 7\ngravity = true", board)
    path = tmp_path / "mine.toml"
    path.write_text(head + "[rules]\n[[rules.wins]]\n" + rules)
    return path


def _refusal(path: Path, capsys: pytest.CaptureFixture[str]) -> str:
    with pytest.raises(SystemExit) as exit_info:
        main(["games", str(path)])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    return err


@pytest.mark.parametrize(
    ("rules", "board", "said"),
    [
        ('shape = "cells"\n', None, r"field rules\.wins\.0: .*needs cells"),
        ('shape = "cells"\ncells = [[0, 0], [0, 0]]\n', None, "written twice"),
        ('shape = "cells"\ncells = [[0, 0]]\nlength = 2\n', None, "not length"),
        ('shape = "line"\nlength = 4\nmirror = true\n', None, "apply to shape"),
        ('shape = "count"\nlength = 4\nexact = true\n', None, "exact and blocked"),
        ('shape = "cells"\ncells = [[0, 0], [0, 1]]\nrotate = "eighth"\n', None, "rotate"),
        (
            'shape = "cells"\ncells = [[0, 0], [0, 7]]\n',
            None,
            r"line \d+, field rules\.wins\.0: this shape cannot be placed on this 6x7 board",
        ),
        (
            'shape = "count"\nlength = 7\ndirections = ["vertical"]\n',
            None,
            "cannot be placed on this 6x7 board",
        ),
        (
            'shape = "cells"\ncells = [[0, 0], [5, 6], [5, 0], [0, 6]]\n',
            "rows = 6\ncols = 7\ngravity = true",
            "cannot be placed on this board with this gravity: it takes at least 12 pieces",
        ),
    ],
)
def test_a_shape_the_board_cannot_hold_is_one_line(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    rules: str,
    board: str | None,
    said: str,
) -> None:
    path = _rules_file(tmp_path, rules, board or "rows = 6\ncols = 7\ngravity = true")
    if "12 pieces" in said:
        text = path.read_text().replace("each = 21", "each = 5")
        path.write_text(text)
    err = _refusal(path, capsys)
    assert f"{path}, line " in err, err
    assert re.search(said, err), err


def test_gravity_counts_the_pieces_under_a_shape(tmp_path: Path) -> None:
    """The same far corners stand on a board without gravity, where nothing holds them up,
    with a supply too small to fill two columns."""
    rules = 'shape = "cells"\ncells = [[0, 0], [5, 6], [5, 0], [0, 6]]\n'
    for board, fits in (
        ("rows = 6\ncols = 7", True),
        ("rows = 6\ncols = 7\ngravity = true", False),
    ):
        path = _rules_file(tmp_path, rules, board)
        path.write_text(path.read_text().replace("each = 21", "each = 5"))
        spec = load_spec(path, str(path))
        if fits:
            assert read_true_rules(path, spec).wins[0].size == 4
        else:
            with pytest.raises(GameFileError, match="with this gravity"):
                read_true_rules(path, spec)


def test_the_exported_schema_writes_every_shape(capsys: pytest.CaptureFixture[str]) -> None:
    import json

    assert main(["schema"]) == 0
    shape = json.loads(capsys.readouterr().out)["game-file"]["$defs"]["WinShape"]["properties"]
    assert shape["shape"]["enum"] == ["line", "square", "cells", "count"]
    assert shape["rotate"]["enum"] == ["quarter", "half", "none"]
    assert {"cells", "mirror"} <= set(shape) and "offsets" in shape["cells"]["description"]

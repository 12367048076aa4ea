"""The true rules of a game as its file writes them (the `rules` table), validated here.

Only the simulated teacher and its scoring read this part of a game file; the robot's
side (`showme.schema.game_file`) keeps it opaque. A win is one of `wins`: a shape (a line
of `length` cells along chosen directions, a `length` x `length` square, any set of
`cells` moved by the symmetries it declares, or a `count` of `length` cells anywhere in
one row, column or diagonal) whose visible pieces either all belong to the player
(`share = "owner"`) or all share one value of a feature (`share = "feature"`, Quarto,
for whoever completes it). `exact` makes a longer line of the same not a win (Gomoku's
"exactly five"); `blocked` makes a line closed at both ends by the other player's pieces
not a win; `covering` says which piece of a stack counts.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from showme.schema.game import GameSpec, game_path
from showme.schema.game_file import (
    GameFile,
    GameFileError,
    describe_error,
    field_line,
    parse_game_file,
)

Direction = Literal["horizontal", "vertical", "diagonal", "antidiagonal"]
#: (row step, column step) of each direction; row 0 is the bottom.
STEPS: dict[str, tuple[int, int]] = {
    "horizontal": (0, 1),
    "vertical": (1, 0),
    "diagonal": (1, 1),
    "antidiagonal": (1, -1),
}


Offset = tuple[int, int]
#: A shape's cells as (row, column) offsets from its lowest row and leftmost column.
Form = frozenset[Offset]


class WinShape(BaseModel):
    """One way to win."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    shape: Literal["line", "square", "cells", "count"] = Field(
        default="line",
        description="line; square (length x length); cells (any set of cells); count "
        "(length pieces anywhere in one row, column or diagonal, touching or not)",
    )
    length: int | None = Field(
        default=None,
        ge=1,
        le=30,
        description="cells of a line, a square's side, or the pieces a count takes; "
        "not with shape = cells",
    )
    directions: tuple[Direction, ...] = Field(
        default=("horizontal", "vertical", "diagonal", "antidiagonal"),
        description="a line's directions, or the lines a count counts in (horizontal: a row)",
    )
    cells: tuple[Offset, ...] = Field(
        default=(),
        description="with shape = cells: the shape's cells as [row, column] offsets, row 0 "
        "the lowest; they need not touch",
    )
    rotate: Literal["quarter", "half", "none"] = Field(
        default="none",
        description="with shape = cells: the turns under which it still wins",
    )
    mirror: bool = Field(
        default=False,
        description="with shape = cells: its mirror image (flipped left to right) wins too",
    )
    share: Literal["owner", "feature"] = "owner"
    #: With share = "feature": the features that may be shared (default: all of them).
    features: tuple[str, ...] = ()
    exact: bool = False
    blocked: bool = False

    @model_validator(mode="after")
    def _fits(self) -> WinShape:
        if (self.exact or self.blocked) and (self.shape != "line" or self.share != "owner"):
            raise ValueError("exact and blocked apply to lines of one player's pieces")
        if self.shape in ("line", "count") and not self.directions:
            raise ValueError(f"a {self.shape} needs at least one direction")
        if self.shape == "cells":
            if not self.cells:
                raise ValueError('shape = "cells" needs cells = [[row, column], ...]')
            if len(set(self.cells)) != len(self.cells):
                raise ValueError("a cell of the shape is written twice")
            if self.length is not None:
                raise ValueError('shape = "cells" takes its size from cells, not length')
        else:
            if self.length is None:
                raise ValueError(f'shape = "{self.shape}" needs a length')
            if self.cells or self.rotate != "none" or self.mirror:
                raise ValueError('cells, rotate and mirror apply to shape = "cells"')
        if self.shape == "count" and self.length is not None and self.length < 2:
            raise ValueError("a count rule counts at least 2 pieces")
        return self

    @property
    def size(self) -> int:
        """How many pieces one placement of this win takes."""
        if self.shape == "cells":
            return len(self.cells)
        length = self.length or 0
        return length * length if self.shape == "square" else length

    def forms(self) -> tuple[Form, ...]:
        """The shape in every orientation it wins in, each once, each moved to row 0 and
        column 0: placed on the board by translation, these are its placements. A count
        rule's forms are its most compact placements (its pieces side by side), the ones
        that say whether it fits and what it costs under gravity."""
        if self.shape == "square":
            side = range(self.length or 0)
            return (frozenset((r, c) for r in side for c in side),)
        if self.shape in ("line", "count"):
            run = range(self.length or 0)
            last = (self.length or 0) - 1
            offsets = {
                "horizontal": [(0, i) for i in run],
                "vertical": [(i, 0) for i in run],
                "diagonal": [(i, i) for i in run],
                "antidiagonal": [(i, last - i) for i in run],
            }
            return tuple(sorted({frozenset(offsets[d]) for d in self.directions}, key=sorted))
        turns = {"none": 1, "half": 2, "quarter": 4}[self.rotate]
        found: set[Form] = set()
        for flip in (False, True) if self.mirror else (False,):
            start = [(r, -c) if flip else (r, c) for r, c in self.cells]
            for quarter in range(0, 4, 4 // turns):
                turned = start
                for _ in range(quarter):  # a quarter turn anticlockwise: (row, col) -> (col, -row)
                    turned = [(c, -r) for r, c in turned]
                low_r = min(r for r, _ in turned)
                low_c = min(c for _, c in turned)
                found.add(frozenset((r - low_r, c - low_c) for r, c in turned))
        return tuple(sorted(found, key=sorted))


class TrueRules(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    wins: tuple[WinShape, ...] = Field(min_length=1)
    #: "top": only the visible piece of a stack counts; "any": a covered piece counts too.
    covering: Literal["top", "any"] = "top"


class GameFileWithRules(GameFile):
    """A whole game file, true rules included: the document `showme schema` exports."""

    rules: TrueRules  # type: ignore[assignment]


def read_true_rules(path: Path, spec: GameSpec) -> TrueRules:
    """The file's true rules, checked against its a-priori part."""
    _, document, text = parse_game_file(path)
    try:
        rules = TrueRules.model_validate(document.get("rules", {}))
    except ValidationError as error:
        raise GameFileError(describe_error(path, text, error, ("rules",))) from None
    names = [f.name for f in spec.piece_features()]
    for index, win in enumerate(rules.wins):
        unknown = [f for f in win.features if f not in names]
        problem = None
        if unknown:
            problem = f"features {unknown} are none of {names}"
        elif win.share == "owner" and spec.owner_feature is None:
            problem = 'share = "owner" needs players who own pieces (an owner_feature)'
        else:
            problem = _unplaceable(spec, win) or _unwinnable(spec, win)
        if problem:
            line = field_line(text, ("rules", "wins", index))
            raise GameFileError(f"{path}, line {line}, field rules.wins.{index}: {problem}")
    return rules


def _unplaceable(spec: GameSpec, win: WinShape) -> str | None:
    """Why this shape never stands on the board, or None: no orientation of it fits, or,
    with gravity, every placement needs more pieces than the supply holds, counting those
    that must stand under it (a piece rests on the one below it)."""
    fitting = [
        form
        for form in win.forms()
        if max(r for r, _ in form) < spec.rows and max(c for _, c in form) < spec.cols
    ]
    if not fitting:
        return f"this shape cannot be placed on this {spec.rows}x{spec.cols} board"
    if not spec.gravity:
        return None
    total = sum(n for _, n in spec.supply)
    needed = min(_stacked(form) for form in fitting)
    if needed <= total:
        return None
    return (
        "this shape cannot be placed on this board with this gravity: it takes at least "
        f"{needed} pieces, counting those under it, and the supply gives {total}"
    )


def _stacked(form: Form) -> int:
    """The pieces a form takes on the bottom row under gravity: in each of its columns,
    every cell up to its highest."""
    highest: dict[int, int] = {}
    for row, col in form:
        highest[col] = max(row, highest.get(col, -1))
    return sum(row + 1 for row in highest.values())


def _unwinnable(spec: GameSpec, win: WinShape) -> str | None:
    """Why the supply cannot make this win at all, or None. Checked when the file is read,
    so that a game nobody can win is refused in one line before any session starts,
    rather than met halfway through one when the teacher cannot set its win up."""
    cells = win.size
    if win.share == "owner":
        index = spec.feature_index(spec.owner_feature or "")
        have = {
            p.name: sum(n for code, n in spec.supply if code[index] == p.owns) for p in spec.players
        }
        if max(have.values()) >= cells:
            return None
        counts = ", ".join(f"{name} {n}" for name, n in have.items())
        return f"no player can make this win: it takes {cells} pieces and the supply gives {counts}"
    shared = win.features or tuple(f.name for f in spec.piece_features())
    most = 0
    for name in shared:
        index = spec.feature_index(name)
        for value in {code[index] for code, _ in spec.supply}:
            most = max(most, sum(n for code, n in spec.supply if code[index] == value))
    if most >= cells:
        return None
    return (
        f"the supply cannot make this win: it takes {cells} pieces sharing a feature and "
        f"at most {most} share one"
    )


@cache
def true_rules(spec: GameSpec) -> TrueRules:
    return read_true_rules(game_path(spec.name), spec)

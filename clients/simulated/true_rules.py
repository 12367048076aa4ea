"""The true rules of a game as its file writes them (the `rules` table), validated here.

Only the simulated teacher and its scoring read this part of a game file; the robot's
side (`showme.schema.game_file`) keeps it opaque. A win is one of `wins`: a shape (a line
of `length` cells along chosen directions, or a `length` x `length` square) whose visible
pieces either all belong to the player (`share = "owner"`) or all share one value of a
feature (`share = "feature"`, Quarto, for whoever completes it). `exact` makes a longer
line of the same not a win (Gomoku's "exactly five"); `blocked` makes a line closed at
both ends by the other player's pieces not a win; `covering` says which piece of a stack
counts.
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


class WinShape(BaseModel):
    """One way to win."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    shape: Literal["line", "square"] = "line"
    length: int = Field(ge=1, le=30)
    directions: tuple[Direction, ...] = ("horizontal", "vertical", "diagonal", "antidiagonal")
    share: Literal["owner", "feature"] = "owner"
    #: With share = "feature": the features that may be shared (default: all of them).
    features: tuple[str, ...] = ()
    exact: bool = False
    blocked: bool = False

    @model_validator(mode="after")
    def _fits(self) -> WinShape:
        if (self.exact or self.blocked) and (self.shape != "line" or self.share != "owner"):
            raise ValueError("exact and blocked apply to lines of one player's pieces")
        if self.shape == "line" and not self.directions:
            raise ValueError("a line needs at least one direction")
        return self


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
        elif win.length > max(spec.rows, spec.cols):
            problem = f"length {win.length} does not fit a {spec.rows}x{spec.cols} board"
        else:
            problem = _unwinnable(spec, win)
        if problem:
            line = field_line(text, ("rules", "wins", index))
            raise GameFileError(f"{path}, line {line}, field rules.wins.{index}: {problem}")
    return rules


def _unwinnable(spec: GameSpec, win: WinShape) -> str | None:
    """Why the supply cannot make this win at all, or None. Checked when the file is read,
    so that a game nobody can win is refused in one line before any session starts,
    rather than met halfway through one when the teacher cannot set its win up."""
    cells = win.length * win.length if win.shape == "square" else win.length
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

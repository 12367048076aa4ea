"""Game files: a game as data (TOML or JSON), read into the robot's a-priori knowledge.

A file has two parts. Its top-level keys and the `board`, `features`, `players`, `supply`
and `priors` tables are what the robot knows before anybody teaches it; they become a
`GameSpec`. The `rules` table holds the true win rules: this module keeps it as an opaque
table and never looks inside, because only the simulated teacher may read it
(`showme.clients.simulated.true_rules` validates it). Every mistake in a file is reported
in one line with the file, the line and the field, never as a traceback.
"""

from __future__ import annotations

import json
import re
import tomllib
from itertools import product
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from showme.schema.game import Feature, GameSpec, Player

DEFAULT_PRIORS = {
    "translate": 0.8,
    "rotate": 0.7,
    "permute": 0.9,
    "other_player": 0.8,
    "quantity": 0.8,
    "pattern": 0.9,
    "longer": 0.8,
    "feature": 0.5,
}


class GameFileError(ValueError):
    """A game file that cannot be read: the message names the file, line and field."""


class BoardShape(BaseModel):
    model_config = ConfigDict(extra="forbid")

    rows: int = Field(ge=1, le=30)
    cols: int = Field(ge=1, le=30)
    gravity: bool = False
    stacking: bool = False


class FeatureEntry(BaseModel):
    model_config = ConfigDict(extra="forbid")

    name: str = Field(min_length=1)
    values: list[str] = Field(min_length=2)
    words: list[str]

    @model_validator(mode="after")
    def _one_word_per_value(self) -> FeatureEntry:
        if len(self.words) != len(self.values):
            raise ValueError(f"{len(self.values)} values need {len(self.values)} words")
        if any(len(v) != 1 or v in "*./+, " for v in self.values):
            raise ValueError("every value is one character, not * . / + , or a space")
        if len(set(self.values)) != len(self.values):
            raise ValueError("values must differ")
        return self


class PlayerEntry(BaseModel):
    model_config = ConfigDict(extra="forbid")

    name: str = Field(min_length=1)
    owns: str | None = None


class SupplyEntry(BaseModel):
    """How many of each piece: `each` of every combination of feature values, or `pieces`
    by code (a code is one value per feature, in the features' order)."""

    model_config = ConfigDict(extra="forbid")

    each: int | None = Field(default=None, ge=1)
    pieces: dict[str, int] | None = None


class GameFile(BaseModel):
    """The robot's a-priori knowledge of a game as written in a game file."""

    model_config = ConfigDict(extra="forbid")

    name: str = Field(pattern=r"^[a-z0-9][a-z0-9-]*$")
    title: str
    piece_word: str = "piece"
    look: Literal["discs", "marks", "quarto", "gobblet"] = "marks"
    owner_feature: str | None = None
    turn_order: Literal["alternate"] = "alternate"
    properties: list[str] | None = None
    board: BoardShape
    features: list[FeatureEntry] = Field(min_length=1)
    players: list[PlayerEntry] = Field(min_length=2, max_length=2)
    supply: SupplyEntry
    priors: dict[str, float] = Field(default_factory=dict)
    #: The true rules: opaque here, read only by the simulated teacher.
    rules: dict[str, Any]

    @model_validator(mode="after")
    def _consistent(self) -> GameFile:
        names = [f.name for f in self.features]
        if self.owner_feature is not None and self.owner_feature not in names:
            raise ValueError(f"owner_feature {self.owner_feature!r} is none of {names}")
        for player in self.players:
            if (player.owns is None) != (self.owner_feature is None):
                raise ValueError("players own pieces exactly when there is an owner_feature")
            if player.owns is not None:
                owner = self.features[names.index(self.owner_feature or "")]
                if player.owns not in owner.values:
                    raise ValueError(f"player {player.name!r} owns {player.owns!r}: no value")
        if self.board.stacking and "size" not in names:
            raise ValueError("a game that stacks needs a feature named size")
        if (self.supply.each is None) == (self.supply.pieces is None):
            raise ValueError("supply takes either each or pieces")
        unknown = set(self.priors) - set(DEFAULT_PRIORS)
        if unknown:
            raise ValueError(f"unknown priors {sorted(unknown)}: use {sorted(DEFAULT_PRIORS)}")
        return self

    def codes(self) -> list[str]:
        return ["".join(c) for c in product(*(f.values for f in self.features))]

    def default_properties(self) -> list[str]:
        """The WinProperty questions: count, shape, a longer line (for pieces someone
        owns), and every feature but ownership."""
        longer = ["longer"] if self.owner_feature is not None else []
        features = [f.name for f in self.features if f.name != self.owner_feature]
        return ["quantity", "pattern", *longer, *features]

    def spec(self, name: str | None = None) -> GameSpec:
        """The spec the robot starts from; `name` is how it is found again (a path)."""
        supply = (
            [(code, self.supply.each) for code in self.codes()]
            if self.supply.each is not None
            else list((self.supply.pieces or {}).items())
        )
        bad = [code for code, _ in supply if code not in self.codes()]
        if bad:
            raise ValueError(f"supply piece {bad[0]!r} is not one value per feature")
        return GameSpec(
            name=name or self.name,
            title=self.title,
            rows=self.board.rows,
            cols=self.board.cols,
            gravity=self.board.gravity,
            stacking=self.board.stacking,
            features=tuple(
                Feature(name=f.name, values=tuple(f.values), words=tuple(f.words))
                for f in self.features
            ),
            owner_feature=self.owner_feature,
            players=tuple(
                Player(id=i, name=p.name, owns=p.owns) for i, p in enumerate(self.players, 1)
            ),
            supply=tuple(supply),
            property_features=tuple(self.properties or self.default_properties()),
            piece_word=self.piece_word,
            look=self.look,
            turn_order=self.turn_order,
            priors=tuple({**DEFAULT_PRIORS, **self.priors}.items()),
        )


def read_game_document(path: Path) -> tuple[dict[str, Any], str]:
    """The parsed file and its text; a syntax error is one line with its place."""
    try:
        text = path.read_text()
    except OSError as error:
        raise GameFileError(f"{path}: cannot read the game file ({error.strerror})") from None
    try:
        document = json.loads(text) if path.suffix == ".json" else tomllib.loads(text)
    except json.JSONDecodeError as error:
        raise GameFileError(f"{path}, line {error.lineno}: not JSON ({error.msg})") from None
    except tomllib.TOMLDecodeError as error:
        raise GameFileError(f"{path}: not TOML ({error})") from None
    if not isinstance(document, dict):
        raise GameFileError(f"{path}, line 1: a game file is one table (an object)")
    return document, text


def field_line(text: str, location: tuple[int | str, ...]) -> int:
    """The line where a field (a pydantic error location) is written: each key searched
    for after the line of the one before it, as a TOML key, table header or JSON key;
    list indices count repeated `[[table]]` headers or array items."""
    lines = text.splitlines()
    at = 0
    for depth, key in enumerate(location):
        if isinstance(key, int):
            parent = location[depth - 1] if depth else ""
            header = re.compile(rf"^\s*\[\[(?:[\w.-]*\.)?{re.escape(str(parent))}\]\]")
            hits = [i for i in range(at, len(lines)) if header.match(lines[i])]
            if len(hits) > key:
                at = hits[key]
            continue
        pattern = re.compile(
            rf"^\s*(?:\[+\s*(?:[\w.-]*\.)?{re.escape(key)}\s*\]+|\"?{re.escape(key)}\"?\s*[=:])"
        )
        for i in range(at, len(lines)):
            if pattern.search(lines[i]):
                at = i
                break
    return at + 1


def describe_error(
    path: Path, text: str, error: ValidationError, within: tuple[str, ...] = ()
) -> str:
    """One line for the first problem pydantic found (`within`: the table validated)."""
    first = error.errors()[0]
    location = (*within, *first["loc"])
    field = ".".join(str(part) for part in location) or "(file)"
    message = first["msg"].removeprefix("Value error, ")
    return f"{path}, line {field_line(text, location)}, field {field}: {message}"


def parse_game_file(path: Path) -> tuple[GameFile, dict[str, Any], str]:
    """The a-priori part, validated, with the raw document and text for the rules' reader."""
    document, text = read_game_document(path)
    try:
        game = GameFile.model_validate(document)
    except ValidationError as error:
        raise GameFileError(describe_error(path, text, error)) from None
    return game, document, text


def load_spec(path: Path, name: str | None = None) -> GameSpec:
    game, _, text = parse_game_file(path)
    try:
        return game.spec(name)
    except ValueError as error:
        line = field_line(text, ("supply",))
        raise GameFileError(f"{path}, line {line}, field supply: {error}") from None

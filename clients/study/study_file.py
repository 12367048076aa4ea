"""Study files: a study as data (TOML), validated into a `StudyFile` with one-line errors.

A study names the games every participant teaches, the conditions compared (a policy, P_u,
a cap on turns and the instructions shown), how participants are assigned to conditions
(`clients.study.assignment`) and how many take part. The model itself is pure; `load_study`
reads the file and checks that its games exist, each problem in one line with the file,
the line and the field, as game files report theirs (`schema.game_file`).
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

from showme.schema.game import UnknownGameError, game_spec
from showme.schema.game_file import GameFileError, describe_error, field_line
from showme.schema.keys import NAME_PATTERN
from showme.service.dialog.policies import POLICIES

NAME = f"^{NAME_PATTERN.pattern}$"


class StudyFileError(ValueError):
    """A study file that cannot be used: the message names the file, line and field."""


class Condition(BaseModel):
    """One arm of the study: what the robot does and what the participant is told."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    name: str = Field(pattern=NAME)
    policy: str
    p_u: float = Field(default=1.0, gt=0.0, le=1.0)
    max_turns: int | None = Field(default=None, ge=1)
    instructions: str

    @field_validator("policy")
    @classmethod
    def _real_policy(cls, policy: str) -> str:
        if policy not in POLICIES:
            raise ValueError(f"unknown policy {policy!r}: choose one of {', '.join(POLICIES)}")
        return policy

    @field_validator("instructions")
    @classmethod
    def _some_text(cls, text: str) -> str:
        if not text.strip():
            raise ValueError("the instructions shown to the participant are empty")
        return text


class AssignmentMethod(BaseModel):
    """`counterbalanced`: conditions in turn, game orders rotated through a balanced Latin
    square; `random`: conditions shuffled in blocks and game orders shuffled, by `seed`."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    method: Literal["counterbalanced", "random"]
    seed: int | None = None

    @model_validator(mode="after")
    def _random_is_seeded(self) -> AssignmentMethod:
        if self.method == "random" and self.seed is None:
            raise ValueError("random assignment needs a seed, so that it can be made again")
        return self


class StudyFile(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    #: At most 40 characters: a participant's learners are named `<study>-<participant>-<n>`.
    name: str = Field(pattern=NAME, max_length=40)
    title: str = ""
    participants: int = Field(ge=1, le=10_000)
    games: tuple[str, ...] = Field(min_length=1)
    assignment: AssignmentMethod
    conditions: tuple[Condition, ...] = Field(min_length=1)

    @field_validator("games")
    @classmethod
    def _games_once(cls, games: tuple[str, ...]) -> tuple[str, ...]:
        if len(set(games)) != len(games):
            raise ValueError(f"a game is listed twice: {list(games)}")
        return games

    @field_validator("conditions")
    @classmethod
    def _names_once(cls, conditions: tuple[Condition, ...]) -> tuple[Condition, ...]:
        names = [c.name for c in conditions]
        twice = sorted({n for n in names if names.count(n) > 1})
        if twice:
            raise ValueError(f"two conditions are named {twice[0]!r}")
        return conditions

    def condition(self, name: str) -> Condition:
        return next(c for c in self.conditions if c.name == name)


def parse_study(text: str, source: Path) -> StudyFile:
    """The study in `text`; a problem is a StudyFileError in one line."""
    try:
        document = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise StudyFileError(f"{source}: not TOML ({error})") from None
    try:
        return StudyFile.model_validate(document)
    except ValidationError as error:
        raise StudyFileError(describe_error(source, text, error)) from None


def load_study(path: Path) -> StudyFile:
    """The study file, validated, with each game resolved: a game's name, or a game file's
    path relative to the study file (then recorded by its absolute path)."""
    try:
        text = path.read_text()
    except OSError as error:
        raise StudyFileError(f"{path}: cannot read the study file ({error.strerror})") from None
    study = parse_study(text, path)
    games = []
    for index, game in enumerate(study.games):
        where = f"{path}, line {field_line(text, ('games',))}, field games.{index}"
        game_file = path.parent / game
        if Path(game).suffix in (".toml", ".json"):
            if not game_file.is_file():
                raise StudyFileError(f"{where}: no game file {game_file}")
            game = str(game_file)
        try:
            games.append(game_spec(game).name)
        except (UnknownGameError, GameFileError) as error:
            raise StudyFileError(f"{where}: {error}") from None
    return study.model_copy(update={"games": tuple(games)})

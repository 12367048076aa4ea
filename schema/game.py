"""Game specs: the robot's a-priori knowledge of a game, never its win rules.

Games are data: every game is a file (`games/*.toml`, or any file a user writes, see
`game_file`), and `game_spec(name)` is the one way the rest of the code gets a spec.
A spec says what the board looks like, which pieces exist and what features they carry,
whether pieces fall or stack, and which functions of Tables 2-4 make sense. The win
rules are exactly what the robot has to learn, so they live with the simulated teacher
(`showme.clients`) and nowhere here.

A piece is written as a short code: one character per feature, in the spec's feature
order (Connect Four `Y`, Gobblet `B3`, Quarto `TDRF`). A pattern generalised over a
feature writes `*` in that feature's place.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

from pydantic import BaseModel, ConfigDict

WILDCARD = "*"


class Feature(BaseModel):
    """One feature of a piece, with its values as single characters and their words."""

    model_config = ConfigDict(frozen=True)

    name: str
    values: tuple[str, ...]
    words: tuple[str, ...]

    def word(self, value: str) -> str:
        if value == WILDCARD:
            return f"any {self.name}"
        return self.words[self.values.index(value)]


class Player(BaseModel):
    """A player; `owns` is the owner-feature value of their pieces (None: pieces are shared)."""

    model_config = ConfigDict(frozen=True)

    id: int
    name: str
    owns: str | None


class GameSpec(BaseModel):
    """What the robot knows of a game before anybody teaches it."""

    model_config = ConfigDict(frozen=True)

    name: str
    title: str
    rows: int
    cols: int
    gravity: bool
    stacking: bool
    features: tuple[Feature, ...]
    owner_feature: str | None
    players: tuple[Player, ...]
    supply: tuple[tuple[str, int], ...]
    property_features: tuple[str, ...]
    piece_word: str
    #: How a terminal and a picture show the pieces: discs, marks, quarto, gobblet.
    look: str = "marks"
    turn_order: str = "alternate"
    #: A-priori probability that a generalisation holds, by function family: what a
    #: robot that knows the family of games expects before it asks (used by `best`).
    priors: tuple[tuple[str, float], ...] = (
        ("translate", 0.8),
        ("rotate", 0.7),
        ("permute", 0.9),
        ("other_player", 0.8),
        ("quantity", 0.8),
        ("pattern", 0.9),
        ("longer", 0.8),
        ("feature", 0.5),
    )

    @property
    def cells(self) -> int:
        return self.rows * self.cols

    def feature(self, name: str) -> Feature:
        for feature in self.features:
            if feature.name == name:
                return feature
        raise KeyError(name)

    def feature_index(self, name: str) -> int:
        return [f.name for f in self.features].index(name)

    def owner_of(self, piece: str) -> str | None:
        if self.owner_feature is None:
            return None
        return piece[self.feature_index(self.owner_feature)]

    def player(self, player_id: int) -> Player:
        for player in self.players:
            if player.id == player_id:
                return player
        raise KeyError(player_id)

    def opponent(self, player_id: int) -> Player:
        return next(p for p in self.players if p.id != player_id)

    def supply_of(self, piece: str) -> int:
        return dict(self.supply).get(piece, 0)

    def prior(self, family: str) -> float:
        return dict(self.priors)[family]

    def piece_features(self) -> tuple[Feature, ...]:
        """Features other than ownership: the ones a WinProperty question can ask about."""
        return tuple(f for f in self.features if f.name != self.owner_feature)

    def describe_piece(self, piece: str) -> str:
        words = [f.word(v) for f, v in zip(self.features, piece, strict=True)]
        return " ".join(words) + f" {self.piece_word}"


def builtin_games() -> list[str]:
    """The names of the game files shipped with showme (`games/*.toml`), in a stable order."""
    from importlib.resources import files

    folder = files("showme.games")
    found = [entry.name.removesuffix(".toml") for entry in folder.iterdir()]
    names = sorted(n for n in found if not n.startswith("_") and not n.endswith(".py"))
    first = [n for n in BUILTIN_ORDER if n in names]
    return first + [n for n in names if n not in first]


#: The paper's four games first, as `--game` has always listed them.
BUILTIN_ORDER = ("connect4", "tictactoe", "quarto", "gobblet")


class UnknownGameError(ValueError):
    pass


def game_path(name: str) -> Path:
    """Where a game is written: a shipped game by its name, or a file by its path."""
    from importlib.resources import as_file, files

    if name in builtin_games():
        with as_file(files("showme.games") / f"{name}.toml") as path:
            return Path(path)
    path = Path(name)
    if path.suffix in (".toml", ".json"):
        if path.is_file():
            return path
        # Named as a file, so a missing file is what went wrong, not an unknown game.
        raise UnknownGameError(f"{name}: no such game file")
    choices = ", ".join(builtin_games())
    raise UnknownGameError(
        f"unknown game {name!r}: choose one of {choices}, or give a .toml or .json game file"
    )


@cache
def game_spec(name: str) -> GameSpec:
    """The one way to get a game's spec: `name` is a shipped game's name or the path of a
    game file. A file's spec is named by its absolute path, so that every event, cache
    and process that meets the name finds the same file again."""
    from showme.schema.game_file import load_spec

    path = game_path(name)
    if name in builtin_games():
        return load_spec(path)
    resolved = str(path.resolve())
    return load_spec(path, resolved) if resolved == name else game_spec(resolved)


def spec_key(spec: GameSpec) -> str | GameSpec:
    """A spec as a cache key: a known game by its name, which hashes in no time (a game
    spec hashes every field, nested models and all, on every lookup); any other spec as
    itself. `game_spec(key)` of a name gives the very spec back."""
    try:
        return spec.name if game_spec(spec.name) is spec else spec
    except ValueError:  # a game of no known name or file (UnknownGameError among them)
        return spec


def spec_of(key: str | GameSpec) -> GameSpec:
    """The spec a `spec_key` stands for: what a cache keyed by it works on."""
    return game_spec(key) if isinstance(key, str) else key


def __getattr__(attribute: str) -> GameSpec:
    """`CONNECT4`, `TICTACTOE`, `QUARTO`, `GOBBLET`: the shipped specs by their old names,
    read from their files when first asked for (nothing is loaded at import)."""
    names = {"CONNECT4": "connect4", "TICTACTOE": "tictactoe", "QUARTO": "quarto"}
    names["GOBBLET"] = "gobblet"
    if attribute in names:
        return game_spec(names[attribute])
    raise AttributeError(attribute)

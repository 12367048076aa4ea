"""Game specs: the robot's a-priori knowledge of a game, never its win rules.

A spec says what the board looks like, which pieces exist and what features they carry,
whether pieces fall or stack, and which functions of Tables 2-4 make sense. The win
rules are exactly what the robot has to learn, so they live with the simulated teacher
(`showme.clients`) and nowhere here.

A piece is written as a short code: one character per feature, in the spec's feature
order (Connect Four `Y`, Gobblet `B3`, Quarto `TDRF`). A pattern generalised over a
feature writes `*` in that feature's place.
"""

from __future__ import annotations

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
    #: A-priori probability that a generalisation holds, by function family: what a
    #: robot that knows the family of games expects before it asks (used by `best`).
    priors: tuple[tuple[str, float], ...] = (
        ("translate", 0.8),
        ("rotate", 0.7),
        ("permute", 0.9),
        ("other_player", 0.8),
        ("quantity", 0.8),
        ("pattern", 0.9),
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


def _supply(codes: list[str], count: int) -> tuple[tuple[str, int], ...]:
    return tuple((code, count) for code in codes)


CONNECT4 = GameSpec(
    name="connect4",
    title="Connect Four",
    rows=6,
    cols=7,
    gravity=True,
    stacking=False,
    features=(Feature(name="color", values=("Y", "R"), words=("yellow", "red")),),
    owner_feature="color",
    players=(Player(id=1, name="yellow", owns="Y"), Player(id=2, name="red", owns="R")),
    supply=_supply(["Y", "R"], 21),
    property_features=("quantity", "pattern"),
    piece_word="disc",
)

TICTACTOE = GameSpec(
    name="tictactoe",
    title="tic-tac-toe",
    rows=3,
    cols=3,
    gravity=False,
    stacking=False,
    features=(Feature(name="mark", values=("X", "O"), words=("X", "O")),),
    owner_feature="mark",
    players=(Player(id=1, name="X", owns="X"), Player(id=2, name="O", owns="O")),
    supply=_supply(["X", "O"], 5),
    property_features=("quantity", "pattern"),
    piece_word="mark",
)

_QUARTO_FEATURES = (
    Feature(name="height", values=("T", "S"), words=("tall", "short")),
    Feature(name="color", values=("D", "L"), words=("dark", "light")),
    Feature(name="shape", values=("R", "Q"), words=("round", "square")),
    Feature(name="fill", values=("F", "H"), words=("solid", "hollow")),
)

QUARTO = GameSpec(
    name="quarto",
    title="Quarto",
    rows=4,
    cols=4,
    gravity=False,
    stacking=False,
    features=_QUARTO_FEATURES,
    owner_feature=None,
    players=(
        Player(id=1, name="first player", owns=None),
        Player(id=2, name="second player", owns=None),
    ),
    supply=_supply([h + c + s + f for h in "TS" for c in "DL" for s in "RQ" for f in "FH"], 1),
    property_features=("quantity", "pattern", "height", "color", "shape", "fill"),
    piece_word="piece",
)

GOBBLET = GameSpec(
    name="gobblet",
    title="Gobblet Gobblers",
    rows=3,
    cols=3,
    gravity=False,
    stacking=True,
    features=(
        Feature(name="color", values=("B", "O"), words=("blue", "orange")),
        Feature(name="size", values=("1", "2", "3"), words=("small", "medium", "large")),
    ),
    owner_feature="color",
    players=(Player(id=1, name="blue", owns="B"), Player(id=2, name="orange", owns="O")),
    supply=_supply([c + s for c in "BO" for s in "123"], 2),
    property_features=("quantity", "pattern", "size"),
    piece_word="piece",
)

GAMES: dict[str, GameSpec] = {g.name: g for g in (CONNECT4, TICTACTOE, QUARTO, GOBBLET)}


class UnknownGameError(ValueError):
    pass


def game_spec(name: str) -> GameSpec:
    """Look a game up by the name `--game` takes; the error names every choice."""
    try:
        return GAMES[name]
    except KeyError:
        choices = ", ".join(GAMES)
        raise UnknownGameError(f"unknown game {name!r}: choose one of {choices}") from None

"""Which games a command may name: over the wire only registered games, locally any file.

A StartSession that comes over Zenoh is from anyone who can reach dialogd's keys; if its
`game` could be any path, dialogd would open and parse whatever file it was told to
(`/etc/...`, a file of gigabytes, a device). So dialogd takes a game by name only: the
shipped games (`showme games`) and the game files in the folders it was started with
(`dialogd --games-dir DIR`: `DIR/NAME.toml` or `DIR/NAME.json` is the game NAME). A path
is refused as `unknown_game`, in one line, before anything is read. The local engine (the
in-process driver, `showme teach --in-process`, `eval`) keeps `--game PATH`: whoever runs
it already reads any file they like.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from showme.schema.game import UnknownGameError, builtin_games

SUFFIXES = (".toml", ".json")


@dataclass(frozen=True)
class AnyGame:
    """Every name or path a local user gives (`game_spec` decides)."""

    def resolve(self, name: str) -> str:
        return name


@dataclass(frozen=True)
class RegisteredGames:
    """The shipped games and the game files in `folders`, by name only."""

    folders: tuple[Path, ...] = ()

    def names(self) -> list[str]:
        found = list(builtin_games())
        for folder in self.folders:
            for suffix in SUFFIXES:
                found += sorted(p.stem for p in folder.glob(f"*{suffix}") if p.stem not in found)
        return found

    def resolve(self, name: str) -> str:
        """The game `name` stands for (a shipped name, or a registered file's absolute
        path, as events name it); a path or an unknown name raises UnknownGameError."""
        if name in builtin_games():
            return name
        for folder in self.folders if _plain_name(name) else ():
            for suffix in SUFFIXES:
                path = folder / f"{name}{suffix}"
                if path.is_file():
                    return str(path.resolve())
        choices = ", ".join(self.names())
        raise UnknownGameError(
            f"unknown game {name!r}: dialogd takes a game by name, one of {choices}"
            + ("" if self.folders else " (dialogd --games-dir DIR adds DIR/NAME.toml)")
        )


def _plain_name(name: str) -> bool:
    """A file name without a folder: `four`, not `../four` or `/etc/four`."""
    return bool(name) and "/" not in name and "\\" not in name and name not in (".", "..")


GameNames = AnyGame | RegisteredGames

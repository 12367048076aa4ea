"""The game files shipped with showme, one TOML file a game (the format: README, "Games
as data"). This folder holds data only: `showme.schema.game.game_spec(name)` reads it."""

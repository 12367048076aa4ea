"""Games are data: every shipped file loads, `--game PATH` takes a user's file, and a
mistake in a file is one line naming the file, the line and the field."""

import json
from pathlib import Path

import pytest

from showme.clients.cli import main
from showme.clients.simulated.true_rules import true_rules
from showme.schema.game import builtin_games, game_path, game_spec
from showme.schema.game_file import GameFileError, load_spec

SHIPPED = builtin_games()


def test_the_paper_games_and_the_variants_ship_as_files() -> None:
    expected = {"connect4", "tictactoe", "quarto", "gobblet"}
    expected |= {"connect4-straight", "quarto-squares", "gomoku", "tictactoe-4x4"}
    expected |= {"tictactoe-4x4-straight"}
    expected |= {"connect4-squares", "connect4-l", "connect4-s", "connect4-column", "corners"}
    assert expected <= set(SHIPPED)
    assert SHIPPED[:4] == ["connect4", "tictactoe", "quarto", "gobblet"]


@pytest.mark.parametrize("name", SHIPPED)
def test_every_shipped_game_loads_with_its_true_rules(name: str) -> None:
    spec = game_spec(name)
    assert spec.name == name and game_path(name).suffix == ".toml"
    assert true_rules(spec).wins
    assert sum(n for _, n in spec.supply) >= spec.cells // 2


def test_the_spec_holds_no_true_rule() -> None:
    """The robot's side keeps the rules table opaque: nothing of it reaches the spec."""
    dumped = json.dumps(game_spec("gomoku").model_dump())
    assert "exact" not in dumped and "wins" not in dumped and "directions" not in dumped


def test_games_lists_every_game_as_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["games", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [r["name"] for r in rows] == SHIPPED
    gomoku = next(r for r in rows if r["name"] == "gomoku")
    assert gomoku["rows"] == 15 and gomoku["wins"] == [
        "exactly 5 in a line, any direction, all one player's"
    ]


def test_schema_exports_the_game_file(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["schema"]) == 0
    schemas = json.loads(capsys.readouterr().out)
    assert "rules" in schemas["game-file"]["properties"]
    assert "WinShape" in json.dumps(schemas["game-file"])


def _write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def _error_line(argv: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    assert exit_info.value.code == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    return err


def test_a_wrong_field_is_named_with_its_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = game_path("tictactoe").read_text().replace("rows = 3", 'rows = "three"')
    path = _write(tmp_path, "bad.toml", text)
    line = next(i for i, t in enumerate(text.splitlines(), 1) if t.startswith("rows ="))
    err = _error_line(["eval", "--game", str(path), "--episodes", "1"], capsys)
    assert f"bad.toml, line {line}, field board.rows" in err


def test_a_wrong_true_rule_is_named_with_its_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = game_path("tictactoe").read_text().replace('shape = "line"', 'shape = "circle"')
    path = _write(tmp_path, "bad.toml", text)
    line = next(i for i, t in enumerate(text.splitlines(), 1) if t.startswith("shape ="))
    with pytest.raises(GameFileError, match=rf"line {line}, field rules\.wins\.0\.shape"):
        true_rules(load_spec(path, str(path)))


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("name = [", "not TOML"),
        ('name = "x"\ntitle = "x"\n', "field board: Field required"),
    ],
)
def test_a_broken_file_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str, needle: str
) -> None:
    path = _write(tmp_path, "broken.toml", text)
    assert needle in _error_line(["teach", "--in-process", "--game", str(path)], capsys)


def test_a_json_game_file_works_like_toml(tmp_path: Path) -> None:
    import tomllib

    document = tomllib.loads(game_path("tictactoe").read_text())
    document["name"] = "tictactoe-json"
    path = _write(tmp_path, "ttt.json", json.dumps(document, indent=2))
    spec = game_spec(str(path))
    assert spec.name == str(path.resolve()) and spec.rows == 3
    assert true_rules(spec).wins[0].length == 3

"""Study files: the template checks clean, and every mistake is one line with its place."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from showme.clients.cli import main
from showme.clients.study.assignment import assign
from showme.clients.study.command import template_text
from showme.clients.study.study_file import StudyFileError, load_study


def _edited(tmp_path: Path, old: str, new: str) -> Path:
    text = template_text()
    assert old in text, old
    path = tmp_path / "study.toml"
    path.write_text(text.replace(old, new, 1))
    return path


def test_init_writes_a_template_that_checks_and_never_overwrites(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "s.toml"
    assert main(["study", "init", str(path)]) == 0
    study = load_study(path)
    assert study.games == ("connect4", "tictactoe") and len(assign(study)) == study.participants
    assert main(["study", "check", str(path)]) == 0
    path.write_text("mine")
    capsys.readouterr()
    assert main(["study", "init", str(path)]) == 2
    assert path.read_text() == "mine" and capsys.readouterr().err.count("\n") == 1


@pytest.mark.parametrize(
    ("old", "new", "where"),
    [
        ('"connect4", "tictactoe"', '"connect4", "chess"', "line 13, field games.1: unknown game"),
        ('"connect4", "tictactoe"', '"mine.toml"', "field games.0: no game file"),
        ('"connect4", "tictactoe"', '"connect4", "connect4"', "field games: a game is listed"),
        (
            'policy = "semi-random"',
            'policy = "clever"',
            "field conditions.1.policy: unknown policy",
        ),
        ("p_u = 1.0", "p_u = 0.0", "field conditions.0.p_u: Input should be greater than 0"),
        ("p_u = 1.0", "p_u = 1.5", "field conditions.0.p_u: Input should be less than"),
        ("max_turns = 40", "max_turns = 0", "field conditions.0.max_turns"),
        ('method = "counterbalanced"', 'method = "random"', "needs a seed"),
        ('method = "counterbalanced"', 'method = "latin"', "field assignment.method"),
        ("participants = 8", "participants = 0", "line 9, field participants"),
        ('name = "random"', 'name = "best"', "field conditions: two conditions are named 'best'"),
        ('name = "pilot"', 'name = "a pilot"', "field name: String should match"),
        ("participants = 8", "participants = 8\ncolour = 1", "field colour: Extra inputs"),
        ('title = "', 'title = """', "not TOML"),
    ],
)
def test_each_mistake_is_one_line_with_its_field(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], old: str, new: str, where: str
) -> None:
    path = _edited(tmp_path, old, new)
    with pytest.raises(StudyFileError, match=re.escape(where)):
        load_study(path)
    capsys.readouterr()
    assert main(["study", "check", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and where in err, err


def test_empty_instructions_are_refused(tmp_path: Path) -> None:
    text = template_text()
    start = text.index('instructions = """')
    end = text.index('"""', start + len('instructions = """')) + 3
    path = tmp_path / "study.toml"
    path.write_text(text[:start] + 'instructions = "   "' + text[end:])
    with pytest.raises(StudyFileError, match=r"conditions\.0\.instructions: the instructions"):
        load_study(path)


def test_a_game_file_is_found_beside_the_study_file(tmp_path: Path) -> None:
    shipped = Path(__file__).parents[2] / "games" / "tictactoe.toml"
    (tmp_path / "mine.toml").write_text(
        shipped.read_text().replace('name = "tictactoe"', 'name = "mine"', 1)
    )
    study = load_study(_edited(tmp_path, '"connect4", "tictactoe"', '"mine.toml"'))
    assert study.games == (str(tmp_path / "mine.toml"),)


def test_check_says_when_the_participants_make_no_full_rotation(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _edited(tmp_path, "participants = 8", "participants = 7")
    capsys.readouterr()
    assert main(["study", "check", str(path)]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert "one full counterbalanced rotation takes 4 participants" in out and "p07" in out
    assert main(["study", "check", str(_edited(tmp_path, "", ""))]) == 0
    assert "rotation" not in capsys.readouterr().out

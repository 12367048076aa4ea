"""`showme plot`: the paper's figures drawn from a learner in a real SQLite file, and the
learning curves from real in-process sessions, judged against facts known apart from the
drawing code (Connect Four has 69 lines of four per player; `showme eval` scores the end)."""

import json
import re
from pathlib import Path

import cv2
import numpy as np
import pytest

from showme.clients.cli import main
from showme.clients.evaluation.curves import learning_curve
from showme.clients.evaluation.evaluate import evaluate


@pytest.fixture(scope="module")
def taught(tmp_path_factory: pytest.TempPathFactory) -> tuple[str, str]:
    """A Connect Four learner taught to full knowledge, in a SQLite file; (db, session)."""
    db = str(tmp_path_factory.mktemp("plots") / "ada.db")
    assert main(["teach", "--in-process", "--learner", "ada", "--db", db, "--json"]) == 0
    return db, _only_session(db)


def _only_session(db: str) -> str:
    import contextlib
    import io

    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        main(["sessions", "--db", db, "--json"])
    (row,) = json.loads(out.getvalue())
    return str(row["session_id"])


@pytest.mark.slow
def test_tree_svg_names_every_line_of_four_for_both_players(
    taught: tuple[str, str], tmp_path: Path
) -> None:
    db, session = taught
    out = tmp_path / "fig4.svg"
    assert main(["plot", "tree", session, "--db", db, "-o", str(out)]) == 0
    text = out.read_text()
    counts = [int(n) for n in re.findall(r"all (\d+): [a-z-]+ line of 4", text)]
    assert sum(counts) == 69  # the lines of four in Connect Four, each counted once
    assert "yellow to move" in text


@pytest.mark.slow
def test_tree_and_beliefs_png_are_pictures_with_their_colours(
    taught: tuple[str, str], tmp_path: Path
) -> None:
    db, session = taught
    for figure in ("tree", "beliefs"):
        out = tmp_path / f"{figure}.png"
        assert main(["plot", figure, session, "--db", db, "-o", str(out)]) == 0
        image = cv2.imread(str(out))
        assert image is not None and image.shape[0] > 200 and image.shape[1] > 400
    beliefs = cv2.imread(str(tmp_path / "beliefs.png"))
    translate_blue = np.array([0xEB, 0x63, 0x25])  # BGR of the Translate bar
    assert (np.abs(beliefs.astype(int) - translate_blue).sum(axis=2) < 30).sum() > 1000
    tree = cv2.imread(str(tmp_path / "tree.png"))
    yellow = np.array([0x15, 0xCC, 0xFA])  # the example paths' yellow discs
    assert (np.abs(tree.astype(int) - yellow).sum(axis=2) < 30).sum() > 500


def test_bad_input_is_one_line_and_exit_2(
    taught: tuple[str, str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    db, _ = taught
    assert main(["plot", "beliefs", "nope", "--db", db, "-o", str(tmp_path / "x.png")]) == 2
    err = capsys.readouterr().err.strip()
    assert "no session 'nope'" in err and len(err.splitlines()) == 1
    with pytest.raises(SystemExit) as exit_info:
        main(["plot", "tree", "nope", "-o", str(tmp_path / "x.txt")])
    assert exit_info.value.code == 2
    assert "must end in .png, .svg, .pdf" in capsys.readouterr().err


def test_learning_curve_starts_at_nothing_and_ends_where_eval_scores() -> None:
    for policy in ("best", "visual"):
        curve = learning_curve("connect4", policy, 4, 1)
        scored = evaluate("connect4", policy, 4, 1)
        assert curve.coverage[0] == 0.0
        assert curve.coverage[-1] == pytest.approx(scored["coverage_mean"])
        assert curve.full_knowledge[-1] == pytest.approx(scored["full_knowledge_rate"])
    best, scored = learning_curve("connect4", "best", 4, 1), evaluate("connect4", "best", 4, 1)
    assert len(best.coverage) == 1 + scored["turns_max"]  # before any question, then each


@pytest.mark.slow
def test_learning_plot_writes_a_png(tmp_path: Path) -> None:
    out = tmp_path / "curves.png"
    assert main(["plot", "learning", "--game", "tictactoe", "--episodes", "2", "-o", str(out)]) == 0
    image = cv2.imread(str(out))
    assert image is not None and image.shape[1] > 600

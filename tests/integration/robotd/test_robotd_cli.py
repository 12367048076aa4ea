"""The robotd command as a user runs it: render, perceive, refusals, help."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from showme.robotd.cli import main
from showme.robotd.synthesis import encode_png

BOARD = "YRY..../R....../......./......./......./......."


@pytest.mark.slow
def test_render_then_perceive(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    image = tmp_path / "q.png"
    assert main(["render", "--board", BOARD, "-o", str(image), "--diagram"]) == 0
    assert image.is_file() and (tmp_path / "q-diagram.png").is_file()
    capsys.readouterr()
    assert main(["perceive", str(image), "--json"]) == 0
    reply = json.loads(capsys.readouterr().out)
    assert reply["board"] == BOARD
    assert len(reply["confidence"]) == 42 and reply["ms"] > 0


def test_perceive_refuses_an_image_without_a_board(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    image = tmp_path / "wall.png"
    image.write_bytes(encode_png(np.full((480, 640, 3), 200, np.uint8)))
    assert main(["perceive", str(image)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.count("\n") == 1 and "no board" in captured.err


def test_a_malformed_board_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["render", "--board", "YYYY.../.......", "-o", str(tmp_path / "x.png")]) == 2
    assert "needs 6 rows" in capsys.readouterr().err
    assert (
        main(
            [
                "render",
                "--board",
                "......./Y....../......./......./......./.......",
                "-o",
                str(tmp_path / "x.png"),
            ]
        )
        == 2
    )
    assert "floats" in capsys.readouterr().err


def test_help_says_what_board_means(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["render", "--help"])
    assert "six rows bottom-up" in capsys.readouterr().out

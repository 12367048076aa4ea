"""Both robots behind the one robot port (`showme.schema.ports.Robot`): the symbolic one
always, the PyBullet Baxter
when the robot library is installed (it is skipped otherwise, with the reason)."""

from __future__ import annotations

import importlib.util

import pytest

from showme.robotd.wire_adapter import PyBulletBackend, SymbolicBackend
from showme.schema.board import Board
from showme.schema.game import CONNECT4
from showme.schema.ports import Robot

PNG = b"\x89PNG\r\n\x1a\n"


def _has_robot_library() -> bool:
    try:
        return importlib.util.find_spec("showme.robotd.scene") is not None
    except ImportError:
        return False


def _backends() -> list[object]:
    real = pytest.param(
        "pybullet",
        marks=pytest.mark.skipif(
            not _has_robot_library(), reason="the robot library (showme.robotd.scene) is absent"
        ),
    )
    return ["symbolic", real]


@pytest.fixture(scope="module", params=_backends())
def robot(request: pytest.FixtureRequest) -> Robot:
    return SymbolicBackend() if request.param == "symbolic" else PyBulletBackend.load()


@pytest.mark.slow
def test_placed_discs_are_observed_where_they_fell(robot: Robot) -> None:
    robot.reset()
    rows = [robot.place(col, piece) for col, piece in [(1, "Y"), (2, "Y"), (1, "R")]]
    assert rows == [0, 0, 1]
    assert robot.observe().tops() == {1: "Y", 2: "Y", 8: "R"}


@pytest.mark.slow
def test_render_leaves_the_real_board_as_it_stood(robot: Robot) -> None:
    robot.reset()
    robot.place(3, "Y")
    hypothetical = Board.from_pieces(CONNECT4, [(6, "Y"), (13, "Y"), (20, "Y"), (27, "Y")])
    assert robot.render(hypothetical).startswith(PNG)
    assert robot.observe().tops() == {3: "Y"}
    robot.reset()
    assert robot.observe().tops() == {}

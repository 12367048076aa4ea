"""Perception reads back what the scene rendered, from any nearby pose and light."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from showme.robotd.bench import random_board
from showme.robotd.camera import CameraPose, capture, head_camera_pose, jittered, jittered_light
from showme.robotd.perception import NoBoardError, detect_board
from showme.robotd.scene import Scene
from showme.robotd.synthesis import encode_png, render_board
from showme.schema.game import CONNECT4
from showme.schema.notation import format_board, parse_board

BOARDS = 24


@pytest.mark.slow
def test_perceive_of_render_is_the_board_under_jitter(scene: Scene) -> None:
    rng = np.random.default_rng(7)
    home = head_camera_pose(scene)
    for _ in range(BOARDS):
        board = random_board(rng)
        pose, shift, turn = jittered(home, rng)
        assert shift >= 0.02 and turn >= 3.0
        observation = detect_board(render_board(scene, board, pose, jittered_light(rng)))
        assert format_board(CONNECT4, observation.board) == format_board(CONNECT4, board)
        assert len(observation.confidence) == 42
        assert observation.min_confidence > 0.5


@pytest.mark.slow
def test_a_saved_png_is_read_the_same(scene: Scene, tmp_path: Path) -> None:
    board = parse_board(CONNECT4, "YRYRYRY/RY...Y./Y....../......./......./.......")
    path = tmp_path / "board.png"
    path.write_bytes(encode_png(render_board(scene, board)))
    observation = detect_board(cv2.imread(str(path)))
    assert observation.board == board
    tl, tr, br, bl = observation.corners
    assert tl[0] < tr[0] and bl[0] < br[0] and tl[1] < bl[1] and tr[1] < br[1]


def _no_board_images(scene: Scene) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(3)
    away = CameraPose(eye=(1.6, 0.0, 1.5), forward=(-0.2, -0.9, -0.4))
    blue_card = np.full((480, 640, 3), 235, np.uint8)
    cv2.rectangle(blue_card, (200, 150), (450, 330), (190, 80, 20), -1)
    return {
        "the scene without the board in view": capture(scene, away),
        "noise": rng.integers(0, 256, (480, 640, 3), dtype=np.uint8),
        "a blank wall": np.full((480, 640, 3), 200, np.uint8),
        "a blue card with no holes": blue_card,
    }


def test_an_image_without_a_board_is_refused(scene: Scene) -> None:
    for name, image in _no_board_images(scene).items():
        with pytest.raises(NoBoardError, match="no board") as refused:
            detect_board(image)
        assert "\n" not in str(refused.value), name


def test_a_board_cut_by_the_image_edge_is_refused(scene: Scene) -> None:
    board = parse_board(CONNECT4, "YR...../......./......./......./......./.......")
    image = render_board(scene, board)
    observation = detect_board(image)
    left = int(min(x for x, _ in observation.corners))
    with pytest.raises(NoBoardError, match="wholly in view"):
        detect_board(np.ascontiguousarray(image[:, left + 40 :]))

"""Baxter's arm fills a board: every disc lands where it was asked, and the camera agrees."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from showme.robotd import baxter
from showme.robotd.arm import ColumnFullError, drop_by_hand, joint_limits, place_by_arm
from showme.robotd.bench import bench_placements
from showme.robotd.camera import capture, head_camera_pose
from showme.robotd.perception import detect_board
from showme.robotd.scene import Scene
from showme.robotd.wire_adapter import PyBulletBackend
from showme.schema.board import Board
from showme.schema.game import CONNECT4
from showme.schema.notation import parse_board


@pytest.mark.slow
def test_42_arm_placements_fill_the_board_as_asked(scene: Scene) -> None:
    placements, expected = bench_placements(scene, seed=5)
    assert len(placements) == 42
    assert all(p.in_asked_column for p in placements)
    assert max(p.ik_error_m for p in placements) < 0.01
    true = scene.true_board()
    assert true == expected
    assert detect_board(capture(scene, head_camera_pose(scene))).board == true
    with pytest.raises(ColumnFullError):
        place_by_arm(scene, 3, "Y")


def test_the_arm_stays_within_joint_limits(scene: Scene) -> None:
    scene.reset()
    place_by_arm(scene, 0, "Y")
    for arm in baxter.ARMS:
        for name, (lower, upper) in zip(arm.joints, joint_limits(scene, arm), strict=True):
            state = scene.pb.getJointState(
                scene.robot, scene.joints[name], physicsClientId=scene.client
            )
            assert lower - 1e-9 <= state[0] <= upper + 1e-9, name


def test_the_teachers_hand_drops_a_disc_and_reset_empties_the_board(scene: Scene) -> None:
    scene.reset()
    first = drop_by_hand(scene, 6, "R")
    second = drop_by_hand(scene, 6, "Y")
    assert (first.landed, second.landed) == ((0, 6), (1, 6))
    assert scene.true_board() == Board.from_pieces(CONNECT4, [(6, "R"), (13, "Y")])
    scene.reset()
    assert scene.true_board() == Board.empty(CONNECT4)
    assert not np.any([d.piece for d in scene.discs])


@pytest.mark.slow
def test_a_hypothetical_render_leaves_the_game_on_the_table(scene: Scene) -> None:
    robot = PyBulletBackend(scene)
    robot.reset()
    robot.place(2, "Y", by="arm")
    robot.place(2, "R", by="hand")
    game = scene.true_board()
    question = parse_board(CONNECT4, "YYYY.../RRR..../......./......./......./.......")
    assert (
        detect_board(
            cv2.imdecode(np.frombuffer(robot.render(question), np.uint8), cv2.IMREAD_COLOR)
        ).board
        == question
    )
    assert scene.true_board() == game
    assert robot.observe() == game

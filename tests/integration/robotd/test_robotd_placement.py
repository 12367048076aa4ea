"""Baxter's arm fills a board: every disc lands where it was asked, and the camera agrees."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from showme.clients.simulated.teacher import SimulatedTeacher
from showme.robotd import baxter
from showme.robotd.arm import ColumnFullError, drop_by_hand, joint_limits, place_by_arm
from showme.robotd.bench import bench_placements
from showme.robotd.camera import capture, head_camera_pose
from showme.robotd.perception import detect_board
from showme.robotd.scene import Scene
from showme.robotd.wire_adapter import PyBulletBackend, on_connect4_board
from showme.schema.acts import Inform, Question, RequestNewWinCondition
from showme.schema.board import Board, board_problems
from showme.schema.game import CONNECT4, builtin_games, game_spec
from showme.schema.notation import parse_board
from showme.service.knowledge.extension import Moves, closure
from showme.service.knowledge.geometry import pattern_from, rotate
from showme.service.knowledge.realize import realize
from showme.service.knowledge.variations import reduced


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


@pytest.mark.slow
@pytest.mark.parametrize(
    "game", [g for g in builtin_games() if on_connect4_board(game_spec(g)) and g != "connect4"]
)
def test_every_variant_on_the_table_is_photographed_as_its_board(scene: Scene, game: str) -> None:
    """The simulated teacher's demonstration of a game played on Connect Four's board (an
    L, an S, a square, a column with a gap: supports and all) and the pictures the robot
    synthesises about it (turned a quarter somewhere, one disc taken away) are legal boards the
    scene sets up and perception reads back as they are."""
    spec = game_spec(game)
    robot = PyBulletBackend(scene)
    robot.reset()
    teacher = SimulatedTeacher(spec, seed=0)
    shown = teacher.reply(Question(act=RequestNewWinCondition(), boards=()))
    assert isinstance(shown, Inform) and shown.demonstration is not None
    demonstration = shown.demonstration
    base = pattern_from([(c, demonstration.board.top(c) or "") for c in demonstration.pattern])
    moved = sorted(closure(base, Moves(translate_all=True), spec.rows, spec.cols), key=str)
    turned = next(
        t for m in moved for a in (90, -90, 180) if (t := rotate(m, a, spec.rows, spec.cols))
    )
    boards = [demonstration.board, realize(spec, turned.pieces)]
    boards += [realize(spec, pieces, like=base) for pieces in reduced(base)[:1]]
    for board in boards:
        assert board is not None and not board_problems(spec, board)
        png = robot.render(board, game)
        seen = detect_board(cv2.imdecode(np.frombuffer(png, np.uint8), cv2.IMREAD_COLOR)).board
        assert seen == board, game
    assert robot.observe() == Board.empty(CONNECT4)

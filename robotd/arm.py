"""Putting discs into the board: by Baxter's arms, or by the teacher's hand.

The left arm serves columns 0-2 and the right arm columns 3-6, each on its own side. An
arm moves kinematically, in joint space, through an approach pose to the release pose
above the column; each pose is solved by PyBullet's inverse kinematics, clipped to the
URDF's joint limits and checked by forward kinematics, and the position error of the
release pose is reported. The gripper points down with its fingers closing across the
disc's thickness, so the disc hangs in the board's plane. Once the disc is let go only
physics moves it: it falls between the plates, down its column, and the placement reports
the cell where it came to rest (read back from the simulation, not assumed).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from showme.robotd import baxter
from showme.robotd import geometry as g
from showme.robotd.scene import DISC_AXIS_ALONG_X, HAND_PARK, Disc, Scene

GRIPPER_DOWN = (0.7071067811865476, 0.7071067811865476, 0.0, 0.0)
"""Gripper z axis pointing down, fingers closing along world x (across the disc)."""
GRIP_DEPTH = g.DISC_RADIUS - 0.008
"""How far below the fingertips the held disc's centre hangs."""
APPROACH_HEIGHT = 0.10
IK_ROUNDS = 30
IK_TOLERANCE = 1e-4
MOTION_FRAMES = 8
"""Joint-space frames per motion: the disc is carried, not teleported (seen with --gui)."""
SETTLE_CHECK_EVERY = 6
MAX_SETTLE_STEPS = 720


class ColumnFullError(ValueError):
    """The column already holds six discs."""


@dataclass(frozen=True)
class Placement:
    by: str
    column: int
    piece: str
    landed: tuple[int, int] | None
    ik_error_m: float
    settle_steps: int
    wall_seconds: float

    @property
    def in_asked_column(self) -> bool:
        return self.landed is not None and self.landed[1] == self.column


def _movable(scene: Scene) -> list[int]:
    """Joint indices of every movable joint, in the order the IK solver returns them."""
    pb = scene.pb
    count = pb.getNumJoints(scene.robot, physicsClientId=scene.client)
    return [
        j
        for j in range(count)
        if pb.getJointInfo(scene.robot, j, physicsClientId=scene.client)[2] != pb.JOINT_FIXED
    ]


def joint_limits(scene: Scene, arm: baxter.Arm) -> list[tuple[float, float]]:
    """The URDF's (lower, upper) limits of the arm's joints."""
    limits = []
    for name in arm.joints:
        info = scene.pb.getJointInfo(scene.robot, scene.joints[name], physicsClientId=scene.client)
        limits.append((float(info[8]), float(info[9])))
    return limits


def gripper_position(scene: Scene, arm: baxter.Arm) -> np.ndarray:
    state = scene.pb.getLinkState(
        scene.robot,
        scene.links[arm.gripper_link],
        computeForwardKinematics=True,
        physicsClientId=scene.client,
    )
    return np.array(state[4])


def reach(scene: Scene, arm: baxter.Arm, target: tuple[float, float, float]) -> float:
    """Move a gripper to a point, pointing down, within joint limits; the error in metres.

    Each round solves from the pose the previous one reached, clips the solution to the
    joint limits, and measures the error by forward kinematics of the clipped pose, so a
    target out of reach shows as a large error instead of a pose Baxter cannot take.
    """
    movable = _movable(scene)
    dofs = [movable.index(scene.joints[name]) for name in arm.joints]
    limits = joint_limits(scene, arm)
    error = math.inf
    for _ in range(IK_ROUNDS):
        solution = scene.pb.calculateInverseKinematics(
            scene.robot,
            scene.links[arm.gripper_link],
            target,
            GRIPPER_DOWN,
            maxNumIterations=200,
            residualThreshold=1e-7,
            physicsClientId=scene.client,
        )
        pose = tuple(
            float(np.clip(solution[d], lo, hi)) for d, (lo, hi) in zip(dofs, limits, strict=True)
        )
        scene.set_joints(arm.joints, pose)
        error = float(np.linalg.norm(gripper_position(scene, arm) - np.array(target)))
        if error < IK_TOLERANCE:
            break
    return error


def _hold(scene: Scene, disc: Disc, at: tuple[float, float, float]) -> None:
    scene.pb.resetBasePositionAndOrientation(
        disc.body, at, DISC_AXIS_ALONG_X, physicsClientId=scene.client
    )
    scene.pb.resetBaseVelocity(disc.body, (0, 0, 0), (0, 0, 0), physicsClientId=scene.client)


def _joint_pose(scene: Scene, arm: baxter.Arm) -> np.ndarray:
    return np.array(
        [
            scene.pb.getJointState(scene.robot, scene.joints[n], physicsClientId=scene.client)[0]
            for n in arm.joints
        ]
    )


def _move(scene: Scene, arm: baxter.Arm, disc: Disc, target: tuple[float, float, float]) -> float:
    """Carry the held disc to a target along a straight line in joint space; the IK error."""
    start = _joint_pose(scene, arm)
    error = reach(scene, arm, target)
    goal = _joint_pose(scene, arm)
    for share in np.linspace(0.0, 1.0, MOTION_FRAMES + 1)[1:]:
        pose = start + share * (goal - start)
        scene.set_joints(arm.joints, tuple(float(q) for q in pose))
        held = gripper_position(scene, arm) - np.array([0.0, 0.0, GRIP_DEPTH])
        _hold(scene, disc, (float(held[0]), float(held[1]), float(held[2])))
    return error


def _settle(scene: Scene, disc: Disc) -> tuple[tuple[int, int] | None, int]:
    """Step until the disc stops moving; the cell it rests in and the steps it took."""
    pb = scene.pb
    steps = 0
    while steps < MAX_SETTLE_STEPS:
        for _ in range(SETTLE_CHECK_EVERY):
            pb.stepSimulation(physicsClientId=scene.client)
        steps += SETTLE_CHECK_EVERY
        linear, angular = pb.getBaseVelocity(disc.body, physicsClientId=scene.client)
        if steps > 30 and np.linalg.norm(linear) < 2e-3 and np.linalg.norm(angular) < 0.05:
            break
    return scene.cell_of(disc), steps


def _check_column(scene: Scene, column: int) -> None:
    if not 0 <= column < g.COLS:
        raise ValueError(f"column {column} does not exist: columns are 0-{g.COLS - 1}")
    board = scene.true_board()
    if board.cells[(g.ROWS - 1) * g.COLS + column]:
        raise ColumnFullError(f"column {column} is full")


def place_by_arm(
    scene: Scene, column: int, piece: str, before_release: Callable[[], None] | None = None
) -> Placement:
    """Baxter holds a disc, moves it above the column, lets it go; physics does the rest.

    `before_release` is called while the disc is held above the column (the demo takes a
    picture then).
    """
    started = time.perf_counter()
    _check_column(scene, column)
    arm = baxter.arm_for_column(column)
    disc = scene.take(piece)
    release = g.above_column(column)
    grip = (release.x, release.y, release.z + GRIP_DEPTH)
    approach = (grip[0] - 0.08, grip[1], grip[2] + APPROACH_HEIGHT)
    scene.set_joints(arm.fingers, arm.finger_closed)
    for waypoint in (approach, grip):
        error = _move(scene, arm, disc, waypoint)
    if before_release is not None:
        before_release()
    scene.set_joints(arm.fingers, arm.finger_open)
    landed, steps = _settle(scene, disc)
    reach(scene, arm, approach)
    scene.rest_arms()
    return Placement("arm", column, piece, landed, error, steps, time.perf_counter() - started)


def drop_by_hand(scene: Scene, column: int, piece: str) -> Placement:
    """The teacher's hand, on the far side of the board, lets a disc go above a column."""
    started = time.perf_counter()
    _check_column(scene, column)
    disc = scene.take(piece)
    release = g.above_column(column)
    palm = (release.x + 0.035, release.y, release.z + 0.02)
    scene.pb.resetBasePositionAndOrientation(
        scene.hand, palm, (0, 0, 0, 1), physicsClientId=scene.client
    )
    _hold(scene, disc, release.as_tuple())
    landed, steps = _settle(scene, disc)
    scene.pb.resetBasePositionAndOrientation(
        scene.hand, HAND_PARK, (0, 0, 0, 1), physicsClientId=scene.client
    )
    return Placement("hand", column, piece, landed, 0.0, steps, time.perf_counter() - started)

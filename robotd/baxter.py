"""Where the real Baxter model lives: the `baxter_description` of `example-robot-data`.

The PyPI package installs the URDF and its Collada meshes under its `cmeel.prefix/share`
folder; the URDF names meshes as `package://example-robot-data/robots/...`, which PyBullet
resolves against that folder once it is an additional search path. Nothing is copied.
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib.metadata import PackageNotFoundError, distribution
from pathlib import Path

PACKAGE = "example-robot-data"
SHARE = "cmeel.prefix/share"
URDF = "example-robot-data/robots/baxter_description/urdf/baxter.urdf"

HEAD_CAMERA_LINK = "head_camera_link"


@dataclass(frozen=True)
class Arm:
    """One of Baxter's arms: its seven joints, its gripper link and fingers, a ready pose."""

    side: str
    joints: tuple[str, ...]
    gripper_link: str
    fingers: tuple[str, str]
    ready: tuple[float, ...]
    finger_open: tuple[float, float] = (0.0, 0.0)
    finger_closed: tuple[float, float] = (0.0175, -0.0175)


RIGHT_READY = (0.675, -1.385, -0.443, 1.747, 0.084, 1.227, 0.996)
"""The right gripper at (0.55, -0.50, 1.15) pointing down: above the table, beside the
board and out of the head camera's view of it (solved once by the arm's own IK)."""
MIRROR = (-1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0)
"""The left arm's joints mirror the right arm's with these signs."""


def _arm(side: str, mirrored: bool) -> Arm:
    prefix = side[0]
    return Arm(
        side=side,
        joints=tuple(f"{side}_{j}" for j in ("s0", "s1", "e0", "e1", "w0", "w1", "w2")),
        gripper_link=f"{side}_gripper",
        fingers=(f"{prefix}_gripper_l_finger_joint", f"{prefix}_gripper_r_finger_joint"),
        ready=tuple(q * m for q, m in zip(RIGHT_READY, MIRROR, strict=True))
        if mirrored
        else RIGHT_READY,
    )


RIGHT_ARM = _arm("right", False)
LEFT_ARM = _arm("left", True)
ARMS = (LEFT_ARM, RIGHT_ARM)


def arm_for_column(column: int, cols: int = 7) -> Arm:
    """The arm on the column's side: the left arm for the robot's left half of the board."""
    return LEFT_ARM if column < cols // 2 else RIGHT_ARM


class BaxterModelMissingError(RuntimeError):
    """The Baxter model cannot be found: the message says what to install."""


@dataclass(frozen=True)
class BaxterFiles:
    urdf: Path
    search_path: Path


def baxter_files() -> BaxterFiles:
    """Locate the installed URDF, or say which package to install."""
    try:
        dist = distribution(PACKAGE)
    except PackageNotFoundError:
        raise BaxterModelMissingError(
            f"the Baxter model comes from the PyPI package {PACKAGE!r}: pip install {PACKAGE}"
        ) from None
    share = Path(str(dist.locate_file(SHARE)))
    urdf = share / URDF
    if not urdf.is_file():
        raise BaxterModelMissingError(f"{PACKAGE} is installed but has no {URDF} under {share}")
    return BaxterFiles(urdf=urdf, search_path=share)

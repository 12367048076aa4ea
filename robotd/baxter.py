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

ARM_JOINTS = ("right_s0", "right_s1", "right_e0", "right_e1", "right_w0", "right_w1", "right_w2")
OTHER_ARM_JOINTS = ("left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2")
GRIPPER_LINK = "right_gripper"
FINGER_JOINTS = ("r_gripper_l_finger_joint", "r_gripper_r_finger_joint")
HEAD_CAMERA_LINK = "head_camera_link"

ARM_READY = (0.55, -0.60, 0.0, 1.60, 0.0, 0.55, 0.0)
"""Right arm raised and bent aside, out of the head camera's view of the board."""
OTHER_ARM_READY = (-0.55, -0.60, 0.0, 1.60, 0.0, 0.55, 0.0)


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

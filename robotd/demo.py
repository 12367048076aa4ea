"""A short scene of play: Baxter puts a few discs in, the camera reads the board.

Writes to a folder: the head camera's picture before and after (`before.png`, `after.png`),
an overview of Baxter at the table (`overview-before.png`, `overview-after.png`, and
`holding.png` with the first disc held above its column), the flat
diagram of what was perceived (`after-diagram.png`), and `boards.json` with the true and
perceived boards and every placement.
"""

from __future__ import annotations

import json
from dataclasses import asdict
from pathlib import Path

import numpy as np

from showme.robotd import geometry as g
from showme.robotd.arm import place_by_arm
from showme.robotd.camera import CameraPose, capture, head_camera_pose
from showme.robotd.perception import detect_board
from showme.robotd.scene import Scene
from showme.robotd.synthesis import diagram_image, encode_png
from showme.schema.game import CONNECT4
from showme.schema.notation import format_board

OVERVIEW = CameraPose(eye=(1.75, 0.8, 1.55), forward=(-0.831, -0.458, -0.315), fov=50.0)
"""From the teacher's side of the table, a little to Baxter's left: robot, arms and board."""


def _snapshot(scene: Scene, folder: Path, name: str) -> str:
    image = capture(scene, head_camera_pose(scene))
    (folder / f"{name}.png").write_bytes(encode_png(image))
    (folder / f"overview-{name}.png").write_bytes(encode_png(capture(scene, OVERVIEW)))
    return format_board(CONNECT4, detect_board(image).board)


def play_demo(scene: Scene, folder: Path, discs: int, seed: int) -> list[str]:
    """Play `discs` moves with the arm from an empty board; returns lines to print."""
    rng = np.random.default_rng(seed)
    scene.reset()
    before = _snapshot(scene, folder, "before")
    heights = [0] * g.COLS
    placements = []

    def picture_holding() -> None:
        (folder / "holding.png").write_bytes(encode_png(capture(scene, OVERVIEW)))

    for turn in range(min(discs, g.ROWS * g.COLS)):
        col = int(rng.choice([c for c in range(g.COLS) if heights[c] < g.ROWS]))
        placements.append(
            place_by_arm(scene, col, "YR"[turn % 2], picture_holding if turn == 0 else None)
        )
        heights[col] += 1
    after = _snapshot(scene, folder, "after")
    perceived = detect_board(capture(scene, head_camera_pose(scene))).board
    (folder / "after-diagram.png").write_bytes(encode_png(diagram_image(perceived)))
    true = format_board(CONNECT4, scene.true_board())
    record = {
        "perceived_before": before,
        "perceived_after": after,
        "true_after": true,
        "placements": [asdict(p) for p in placements],
    }
    (folder / "boards.json").write_text(json.dumps(record, indent=2) + "\n")
    lines = [f"before   {before}"]
    for p in placements:
        lines.append(
            f"{p.piece} into column {p.column}: landed at {p.landed}, "
            f"IK error {p.ik_error_m * 1000:.2f} mm, {p.wall_seconds:.2f} s"
        )
    lines += [f"after    {after}", f"true     {true}", f"wrote {folder}/"]
    return lines

"""Measured figures of robotd: perception on rendered boards, placements by the arm.

Boards are drawn as games are played (yellow first, then turns, each disc into a random
column that is not full), with 0 to 41 discs, so every board is legal and every fill level
from empty to nearly full comes up. With jitter, every board is seen from its own camera
pose (moved 2-4 cm, turned 3-5 degrees) under its own light.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from showme.robotd import geometry as g
from showme.robotd.arm import Placement, place_by_arm
from showme.robotd.camera import Light, head_camera_pose, jittered, jittered_light
from showme.robotd.perception import NoBoardError, detect_board
from showme.robotd.scene import Scene
from showme.robotd.synthesis import render_board
from showme.schema.board import Board
from showme.schema.game import CONNECT4

Progress = Callable[[], None]


def random_board(rng: np.random.Generator, max_discs: int = 41) -> Board:
    """A board reached by legal play: discs alternate from yellow, columns never overflow."""
    board = Board.empty(CONNECT4)
    heights = [0] * g.COLS
    for turn in range(int(rng.integers(0, max_discs + 1))):
        open_columns = [c for c in range(g.COLS) if heights[c] < g.ROWS]
        col = int(rng.choice(open_columns))
        board = board.place(heights[col] * g.COLS + col, "YR"[turn % 2])
        heights[col] += 1
    return board


@dataclass
class PerceptionBench:
    boards: int = 0
    cells_right: int = 0
    boards_right: int = 0
    refused: int = 0
    render_ms: list[float] = field(default_factory=list)
    perceive_ms: list[float] = field(default_factory=list)
    camera_shift_cm: list[float] = field(default_factory=list)
    camera_turn_deg: list[float] = field(default_factory=list)

    def figures(self) -> dict[str, float | int]:
        cells = self.boards * g.ROWS * g.COLS
        figures: dict[str, float | int] = {
            "boards": self.boards,
            "cell_accuracy": self.cells_right / cells if cells else 0.0,
            "board_accuracy": self.boards_right / self.boards if self.boards else 0.0,
            "render_ms_median": statistics.median(self.render_ms) if self.render_ms else 0.0,
            "perceive_ms_median": (
                statistics.median(self.perceive_ms) if self.perceive_ms else 0.0
            ),
            "refused": self.refused,
        }
        if self.camera_shift_cm:
            figures["camera_shift_cm_min"] = min(self.camera_shift_cm)
            figures["camera_turn_deg_min"] = min(self.camera_turn_deg)
        return figures


def bench_perception(
    scene: Scene, boards: int, seed: int, jitter: bool, tick: Progress = lambda: None
) -> PerceptionBench:
    """Render random boards, perceive them, count what came back right."""
    rng = np.random.default_rng(seed)
    home = head_camera_pose(scene)
    result = PerceptionBench()
    for _ in range(boards):
        board = random_board(rng)
        pose, light = home, Light()
        if jitter:
            pose, shift, turn = jittered(home, rng)
            light = jittered_light(rng)
            result.camera_shift_cm.append(shift * 100)
            result.camera_turn_deg.append(turn)
        started = time.perf_counter()
        image = render_board(scene, board, pose, light)
        rendered = time.perf_counter()
        result.boards += 1
        result.render_ms.append((rendered - started) * 1000)
        try:
            seen = detect_board(image).board
        except NoBoardError:
            result.refused += 1
            tick()
            continue
        result.perceive_ms.append((time.perf_counter() - rendered) * 1000)
        right = sum(a == b for a, b in zip(seen.cells, board.cells, strict=True))
        result.cells_right += right
        result.boards_right += int(right == len(board.cells))
        tick()
    return result


def fill_order(rng: np.random.Generator) -> list[int]:
    """Columns in a random order that fills the board: each column six times."""
    columns = [c for c in range(g.COLS) for _ in range(g.ROWS)]
    rng.shuffle(columns)
    return columns


def bench_placements(
    scene: Scene, seed: int, tick: Progress = lambda: None
) -> tuple[list[Placement], Board]:
    """Fill an empty board with 42 arm placements; returns them and the expected board."""
    rng = np.random.default_rng(seed)
    scene.reset()
    expected = Board.empty(CONNECT4)
    heights = [0] * g.COLS
    placements = []
    for turn, col in enumerate(fill_order(rng)):
        piece = "YR"[turn % 2]
        placements.append(place_by_arm(scene, col, piece))
        expected = expected.place(heights[col] * g.COLS + col, piece)
        heights[col] += 1
        tick()
    return placements, expected


def placement_figures(
    placements: list[Placement], expected: Board, true: Board, perceived: Board | None
) -> dict[str, float | int | bool]:
    return {
        "placements": len(placements),
        "landed_in_asked_column": sum(p.in_asked_column for p in placements),
        "ik_error_mm_max": max(p.ik_error_m for p in placements) * 1000,
        "placement_s_median": statistics.median(p.wall_seconds for p in placements),
        "placement_s_max": max(p.wall_seconds for p in placements),
        "true_board_as_expected": true == expected,
        "perceived_board_as_true": perceived == true,
    }

"""The simulated world: floor, table, a Connect Four board, 42 discs and Baxter.

Built once per process (`shared_scene`), because loading Baxter's meshes takes about two
seconds; every later use only moves bodies. The board is static geometry made of boxes
(two plates, the column walls, the bottom bar, two feet) with plate visuals that have
round holes. Discs are a fixed pool: a disc in play carries a piece code, the others wait
out of sight behind the robot. The true board is read from the discs' poses, never from
what was asked of them.
"""

from __future__ import annotations

import contextlib
import functools
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

from showme.robotd import baxter
from showme.robotd import geometry as g
from showme.robotd.plate_mesh import plate_mesh
from showme.robotd.quiet import quiet_native_output
from showme.schema.board import Board

BLUE = (0.05, 0.25, 0.80, 1.0)
GREY = (0.35, 0.35, 0.38, 1.0)
TABLE_WHITE = (0.82, 0.82, 0.80, 1.0)
FLOOR_GREY = (0.30, 0.30, 0.32, 1.0)
SKIN = (0.87, 0.68, 0.56, 1.0)
PIECE_RGBA = {"Y": (0.98, 0.82, 0.06, 1.0), "R": (0.82, 0.06, 0.06, 1.0)}
DISC_AXIS_ALONG_X = (0.0, 0.7071067811865476, 0.0, 0.7071067811865476)
PARK_X = -1.5
HAND_PARK = (-2.0, 0.0, 0.1)
TIME_STEP = 1 / 480
CCD_RADIUS = 0.002


@dataclass
class Disc:
    body: int
    piece: str | None = None


@dataclass
class Scene:
    """Handles of one PyBullet world; methods only move what is already there."""

    pb: Any
    client: int
    robot: int
    joints: dict[str, int]
    links: dict[str, int]
    discs: list[Disc]
    hand: int
    load_seconds: float
    board_bodies: list[int] = field(default_factory=list)
    robot_colours: dict[int, tuple[float, ...]] = field(default_factory=dict)
    """Each robot link's own colour, to restore after a render that culled the link."""

    def park(self, disc: Disc) -> None:
        """Put a disc away, out of the board and out of sight."""
        index = self.discs.index(disc)
        position = (PARK_X - 0.05 * (index // 14), -0.35 + 0.05 * (index % 14), 0.02)
        self.pb.resetBasePositionAndOrientation(
            disc.body, position, DISC_AXIS_ALONG_X, physicsClientId=self.client
        )
        self.pb.resetBaseVelocity(disc.body, (0, 0, 0), (0, 0, 0), physicsClientId=self.client)
        disc.piece = None

    def reset(self) -> None:
        """Empty the board: every disc back in the supply."""
        for disc in self.discs:
            self.park(disc)

    def take(self, piece: str) -> Disc:
        """A free disc from the supply, painted as the piece asked for."""
        for disc in self.discs:
            if disc.piece is None:
                disc.piece = piece
                self.pb.changeVisualShape(
                    disc.body, -1, rgbaColor=PIECE_RGBA[piece], physicsClientId=self.client
                )
                return disc
        raise RuntimeError("all 42 discs are on the board")

    @contextlib.contextmanager
    def hypothetical(self) -> Iterator[None]:
        """Set up another board for a while; the game on the table is put back afterwards.

        A visual question must not disturb the real game: every disc's pose, velocity and
        piece is recorded and restored.
        """
        pb, client = self.pb, self.client
        saved = [
            (
                disc,
                disc.piece,
                pb.getBasePositionAndOrientation(disc.body, physicsClientId=client),
                pb.getBaseVelocity(disc.body, physicsClientId=client),
            )
            for disc in self.discs
        ]
        try:
            yield
        finally:
            for disc, piece, (position, orientation), (linear, angular) in saved:
                pb.resetBasePositionAndOrientation(
                    disc.body, position, orientation, physicsClientId=client
                )
                pb.resetBaseVelocity(disc.body, linear, angular, physicsClientId=client)
                disc.piece = piece
                if piece is not None:
                    pb.changeVisualShape(
                        disc.body, -1, rgbaColor=PIECE_RGBA[piece], physicsClientId=client
                    )

    def show(self, board: Board) -> None:
        """Set the discs of a (legal) board directly in their cells, for rendering."""
        self.reset()
        for cell, piece in board.tops().items():
            row, col = board.row_col(cell)
            disc = self.take(piece)
            self.pb.resetBasePositionAndOrientation(
                disc.body,
                g.cell_centre(row, col).as_tuple(),
                DISC_AXIS_ALONG_X,
                physicsClientId=self.client,
            )

    def set_joints(self, names: tuple[str, ...], values: tuple[float, ...]) -> None:
        """Move joints at once and hold them there when the simulation steps."""
        indices = [self.joints[n] for n in names]
        for index, value in zip(indices, values, strict=True):
            self.pb.resetJointState(self.robot, index, value, physicsClientId=self.client)
        self.pb.setJointMotorControlArray(
            self.robot,
            indices,
            self.pb.POSITION_CONTROL,
            targetPositions=list(values),
            forces=[500.0] * len(indices),
            physicsClientId=self.client,
        )

    def rest_arms(self) -> None:
        """Both arms raised aside, clear of the camera's view of the board."""
        for arm in baxter.ARMS:
            self.set_joints(arm.joints, arm.ready)
            self.set_joints(arm.fingers, arm.finger_open)

    def cell_of(self, disc: Disc) -> tuple[int, int] | None:
        """(row, column) of the cell a disc is in, or None when it is not in the board."""
        (x, y, z), _ = self.pb.getBasePositionAndOrientation(disc.body, physicsClientId=self.client)
        col = round(g.COLS / 2 - 0.5 - y / g.COL_PITCH)
        row = round((z - g.FRAME_BOTTOM_Z - g.BOTTOM_MARGIN) / g.ROW_PITCH - 0.5)
        inside = abs(x - g.BOARD_X) < g.FRAME_DEPTH / 2 and 0 <= col < g.COLS
        return (row, col) if inside and 0 <= row < g.ROWS else None

    def true_board(self) -> Board:
        """The board as the simulation has it: each disc in play at the cell it rests in."""
        cells: list[tuple[str, ...]] = [()] * (g.ROWS * g.COLS)
        for disc in self.discs:
            where = self.cell_of(disc) if disc.piece is not None else None
            if where is not None and disc.piece is not None:
                cell = where[0] * g.COLS + where[1]
                cells[cell] = (*cells[cell], disc.piece)
        return Board(rows=g.ROWS, cols=g.COLS, cells=tuple(cells))


def _box(
    pb: Any,
    client: int,
    half: tuple[float, float, float],
    at: tuple[float, ...],
    rgba: tuple[float, ...],
    visual: int | None = None,
) -> int:
    collision = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, physicsClientId=client)
    if visual is None:
        visual = pb.createVisualShape(
            pb.GEOM_BOX, halfExtents=half, rgbaColor=rgba, physicsClientId=client
        )
    return int(pb.createMultiBody(0, collision, visual, at, physicsClientId=client))


def _build_board(pb: Any, client: int) -> list[int]:
    """Plates with holes, column walls, bottom bar and feet, all static."""
    vertices, indices, normals = plate_mesh(g.PLATE_THICKNESS)

    def plate_visual() -> int:
        # One visual per plate: the CPU renderer draws a shared mesh only once.
        return int(
            pb.createVisualShape(
                pb.GEOM_MESH,
                vertices=vertices,
                indices=indices,
                normals=normals,
                rgbaColor=BLUE,
                physicsClientId=client,
            )
        )

    mid_z = g.FRAME_BOTTOM_Z + g.FRAME_HEIGHT / 2
    plate_half = (g.PLATE_THICKNESS / 2, g.FRAME_WIDTH / 2, g.FRAME_HEIGHT / 2)
    offset = (g.SLOT_GAP + g.PLATE_THICKNESS) / 2
    bodies = [
        _box(pb, client, plate_half, (g.BOARD_X - offset, 0, mid_z), BLUE, plate_visual()),
        _box(pb, client, plate_half, (g.BOARD_X + offset, 0, mid_z), BLUE, plate_visual()),
    ]
    slot_half_depth = g.SLOT_GAP / 2
    wall_height = g.ROWS * g.ROW_PITCH
    wall_z = g.FRAME_BOTTOM_Z + g.BOTTOM_MARGIN + wall_height / 2
    for k in range(g.COLS + 1):
        y = (g.COLS / 2 - k) * g.COL_PITCH
        width = g.DIVIDER
        if k in (0, g.COLS):  # the frame's sides, outside the grid of holes
            width = g.SIDE_MARGIN
            y += g.SIDE_MARGIN / 2 if k == 0 else -g.SIDE_MARGIN / 2
        bodies.append(
            _box(
                pb,
                client,
                (slot_half_depth, width / 2, wall_height / 2),
                (g.BOARD_X, y, wall_z),
                BLUE,
            )
        )
    bodies.append(
        _box(
            pb,
            client,
            (slot_half_depth, g.FRAME_WIDTH / 2, g.BOTTOM_MARGIN / 2),
            (g.BOARD_X, 0, g.FRAME_BOTTOM_Z + g.BOTTOM_MARGIN / 2),
            BLUE,
        )
    )
    for side in (-1, 1):
        y = side * (g.FRAME_WIDTH / 2 - 0.01)
        bodies.append(
            _box(
                pb,
                client,
                (0.06, 0.012, g.FOOT_HEIGHT / 2),
                (g.BOARD_X, y, g.TABLE_TOP + g.FOOT_HEIGHT / 2),
                GREY,
            )
        )
    return bodies


def _build_discs(pb: Any, client: int) -> list[Disc]:
    collision = pb.createCollisionShape(
        pb.GEOM_CYLINDER, radius=g.DISC_RADIUS, height=g.DISC_THICKNESS, physicsClientId=client
    )
    visual = pb.createVisualShape(
        pb.GEOM_CYLINDER,
        radius=g.DISC_RADIUS,
        length=g.DISC_THICKNESS,
        rgbaColor=PIECE_RGBA["Y"],
        physicsClientId=client,
    )
    discs = []
    for _ in range(g.ROWS * g.COLS):
        body = pb.createMultiBody(
            0.005, collision, visual, (PARK_X, 0, 0.02), DISC_AXIS_ALONG_X, physicsClientId=client
        )
        # Swept-sphere CCD: a disc falling 25 cm moves more than its thickness per step.
        pb.changeDynamics(
            body,
            -1,
            lateralFriction=0.3,
            restitution=0.05,
            ccdSweptSphereRadius=CCD_RADIUS,
            physicsClientId=client,
        )
        discs.append(Disc(body=int(body)))
    return discs


def _build_hand(pb: Any, client: int) -> int:
    """The teacher's hand: a palm and a thumb, enough to be seen letting a disc go."""
    visual = pb.createVisualShapeArray(
        shapeTypes=[pb.GEOM_BOX, pb.GEOM_BOX],
        halfExtents=[[0.045, 0.012, 0.05], [0.012, 0.01, 0.03]],
        visualFramePositions=[[0.0, 0.0, 0.0], [-0.03, 0.0, -0.05]],
        rgbaColors=[SKIN, SKIN],
        physicsClientId=client,
    )
    return int(pb.createMultiBody(0, -1, visual, HAND_PARK, physicsClientId=client))


def _load_baxter(pb: Any, client: int) -> tuple[int, dict[str, int], dict[str, int]]:
    files = baxter.baxter_files()
    pb.setAdditionalSearchPath(str(files.search_path), physicsClientId=client)
    with quiet_native_output():
        robot = int(
            pb.loadURDF(
                str(files.urdf), (0, 0, g.BAXTER_BASE_Z), useFixedBase=True, physicsClientId=client
            )
        )
    joints, links = {}, {}
    for j in range(pb.getNumJoints(robot, physicsClientId=client)):
        info = pb.getJointInfo(robot, j, physicsClientId=client)
        joints[info[1].decode()] = j
        links[info[12].decode()] = j
    for link in range(-1, pb.getNumJoints(robot, physicsClientId=client)):
        # Driven kinematically: the arm never pushes the board or the discs about.
        pb.setCollisionFilterGroupMask(robot, link, 0, 0, physicsClientId=client)
    return robot, joints, links


def load_scene(gui: bool = False) -> Scene:
    """Build the world in a new PyBullet client (DIRECT unless a GUI is asked for)."""
    started = time.perf_counter()
    with quiet_native_output():
        import pybullet as pb

        client = pb.connect(pb.GUI if gui else pb.DIRECT)
    pb.setGravity(0, 0, -9.81, physicsClientId=client)
    pb.setPhysicsEngineParameter(fixedTimeStep=TIME_STEP, physicsClientId=client)
    floor = pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=client)
    floor_visual = pb.createVisualShape(
        pb.GEOM_BOX, halfExtents=(4, 4, 0.001), rgbaColor=FLOOR_GREY, physicsClientId=client
    )
    pb.createMultiBody(0, floor, floor_visual, (0, 0, 0), physicsClientId=client)
    tx, ty, tz = g.TABLE_SIZE
    _box(
        pb,
        client,
        (tx / 2, ty / 2, tz / 2),
        (g.BOARD_X + 0.05, 0, g.TABLE_TOP - tz / 2),
        TABLE_WHITE,
    )
    for leg_x in (g.BOARD_X - 0.25, g.BOARD_X + 0.35):
        for leg_y in (-0.55, 0.55):
            _box(
                pb,
                client,
                (0.025, 0.025, (g.TABLE_TOP - tz) / 2),
                (leg_x, leg_y, (g.TABLE_TOP - tz) / 2),
                GREY,
            )
    board_bodies = _build_board(pb, client)
    discs = _build_discs(pb, client)
    hand = _build_hand(pb, client)
    robot, joints, links = _load_baxter(pb, client)
    scene = Scene(
        pb=pb,
        client=client,
        robot=robot,
        joints=joints,
        links=links,
        discs=discs,
        hand=hand,
        load_seconds=0.0,
        board_bodies=board_bodies,
    )
    scene.robot_colours = {
        int(shape[1]): tuple(shape[7])
        for shape in pb.getVisualShapeData(robot, physicsClientId=client)
    }
    scene.reset()
    scene.rest_arms()
    scene.load_seconds = time.perf_counter() - started
    return scene


@functools.cache
def shared_scene() -> Scene:
    """The one scene of this process, built on first use."""
    return load_scene()

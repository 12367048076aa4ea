"""The camera that looks at the board, its light, and the images it takes.

The camera sits where Baxter's head camera is (the `head_camera` link of the URDF) and is
aimed at the board's centre, as the real head would be turned towards the game; it looks
down on the board at about 50 degrees, so perception must undo a strong perspective.
Images are 640 x 480 by default, rendered by PyBullet's CPU renderer (no display needed).
Jitter moves the camera by 2-4 cm and turns it by 3-5 degrees about a random axis, and
changes the light's direction, colour and strength: what the bench uses to show that
perception does not depend on one pose or one light.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from showme.robotd import baxter
from showme.robotd import geometry as g
from showme.robotd.scene import Scene

WIDTH, HEIGHT = 640, 480
FOV_DEGREES = 30.0
NEAR, FAR = 0.3, 3.0
CULL_PADDING = 0.05
"""Metres added around a link's collision box: its meshes reach a little beyond it."""
Vec = tuple[float, float, float]


@dataclass(frozen=True)
class CameraPose:
    eye: Vec
    forward: Vec
    up: Vec = (0.0, 0.0, 1.0)
    fov: float = FOV_DEGREES


@dataclass(frozen=True)
class Light:
    direction: Vec = (-0.6, 0.3, 1.0)
    colour: Vec = (1.0, 1.0, 1.0)
    ambient: float = 0.55
    diffuse: float = 0.55
    specular: float = 0.15


def _unit(v: NDArray[np.float64]) -> NDArray[np.float64]:
    return v / float(np.linalg.norm(v))


def _vec(v: NDArray[np.float64]) -> Vec:
    return (float(v[0]), float(v[1]), float(v[2]))


def head_camera_pose(scene: Scene) -> CameraPose:
    """Baxter's head camera position, looking at the middle of the board."""
    link = scene.links[baxter.HEAD_CAMERA_LINK]
    eye = np.array(scene.pb.getLinkState(scene.robot, link, physicsClientId=scene.client)[4])
    target = np.array(g.frame_centre().as_tuple())
    return CameraPose(eye=_vec(eye), forward=_vec(_unit(target - eye)))


def _rotate(v: NDArray[np.float64], axis: NDArray[np.float64], angle: float) -> NDArray[np.float64]:
    """Rodrigues' rotation of v about a unit axis."""
    return (
        v * math.cos(angle)
        + np.cross(axis, v) * math.sin(angle)
        + axis * float(np.dot(axis, v)) * (1 - math.cos(angle))
    )


def jittered(pose: CameraPose, rng: np.random.Generator) -> tuple[CameraPose, float, float]:
    """The pose moved by 2-4 cm and turned by 3-5 degrees; also returns both amounts."""
    shift = _unit(rng.normal(size=3)) * rng.uniform(0.02, 0.04)
    axis = _unit(rng.normal(size=3))
    angle = math.radians(rng.uniform(3.0, 5.0))
    forward = _rotate(np.array(pose.forward), axis, angle)
    up = _rotate(np.array(pose.up), axis, angle)
    eye = np.array(pose.eye) + shift
    moved = replace(pose, eye=_vec(eye), forward=_vec(forward), up=_vec(up))
    return moved, float(np.linalg.norm(shift)), math.degrees(angle)


def jittered_light(rng: np.random.Generator) -> Light:
    """A light from another side, slightly tinted, brighter or dimmer."""
    direction = (rng.uniform(-1.0, 0.2), rng.uniform(-1.0, 1.0), rng.uniform(0.4, 1.2))
    tint = rng.uniform(0.85, 1.0, size=3)
    return Light(
        direction=direction,
        colour=_vec(tint / tint.max()),
        ambient=float(rng.uniform(0.35, 0.7)),
        diffuse=float(rng.uniform(0.3, 0.7)),
        specular=float(rng.uniform(0.0, 0.3)),
    )


def _links_out_of_view(scene: Scene, view: Any, projection: Any) -> list[int]:
    """Robot links whose (padded) bounding box lies wholly outside the view frustum.

    The CPU renderer rasterises every triangle it is given, visible or not, and most of
    Baxter is behind its own head camera; leaving those links out of a render changes no
    pixel and saves about a third of the time.
    """
    pb = scene.pb
    clip_from_world = np.array(projection).reshape(4, 4).T @ np.array(view).reshape(4, 4).T
    hidden = []
    for link in scene.robot_colours:
        low, high = pb.getAABB(scene.robot, link, physicsClientId=scene.client)
        low, high = np.array(low) - CULL_PADDING, np.array(high) + CULL_PADDING
        corners = np.array(
            [
                [x, y, z, 1.0]
                for x in (low[0], high[0])
                for y in (low[1], high[1])
                for z in (low[2], high[2])
            ]
        )
        x, y, z, w = clip_from_world @ corners.T
        if (
            (x > w).all()
            or (x < -w).all()
            or (y > w).all()
            or (y < -w).all()
            or (z < -w).all()
            or (z > w).all()
        ):
            hidden.append(link)
    return hidden


def capture(
    scene: Scene,
    pose: CameraPose,
    light: Light = Light(),
    size: tuple[int, int] = (WIDTH, HEIGHT),
) -> NDArray[np.uint8]:
    """Render what the camera sees, as an OpenCV BGR image."""
    pb = scene.pb
    width, height = size
    target = np.array(pose.eye) + np.array(pose.forward)
    view = pb.computeViewMatrix(pose.eye, _vec(target), pose.up, physicsClientId=scene.client)
    projection = pb.computeProjectionMatrixFOV(
        pose.fov, width / height, NEAR, FAR, physicsClientId=scene.client
    )
    hidden = _links_out_of_view(scene, view, projection)
    for link in hidden:
        pb.changeVisualShape(
            scene.robot, link, rgbaColor=(0, 0, 0, 0), physicsClientId=scene.client
        )
    try:
        _, _, rgba, _, _ = pb.getCameraImage(
            width,
            height,
            view,
            projection,
            lightDirection=light.direction,
            lightColor=light.colour,
            lightAmbientCoeff=light.ambient,
            lightDiffuseCoeff=light.diffuse,
            lightSpecularCoeff=light.specular,
            shadow=0,
            renderer=pb.ER_TINY_RENDERER,
            physicsClientId=scene.client,
        )
    finally:
        for link in hidden:
            pb.changeVisualShape(
                scene.robot, link, rgbaColor=scene.robot_colours[link], physicsClientId=scene.client
            )
    pixels = np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)
    return np.ascontiguousarray(pixels[:, :, 2::-1])

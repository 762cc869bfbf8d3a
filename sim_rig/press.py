"""Scripted presses and taps with the simulated arm, on the world directly (no bus): for `tactex rig
view`, the rig benchmark and datasets. The probe that services/arm runs over the bus is the product's."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from services.tactile.metrics import detect_markers, is_contact, marker_displacement, ssim_volume
from sim_rig.control.cartesian import tool_down
from sim_rig.touch import OBJECT_GROUP
from sim_rig.world import World

STEP_MM = 0.25
SEARCH_STEP_MM = 1.0
HOVER_M = 0.02


@dataclass
class Press:
    reference: np.ndarray
    frames: list[np.ndarray]
    depths_mm: list[float]  # commanded depth below the object's top
    sim_s: float


def top_of(world: World, name: str) -> np.ndarray:
    """The object's surface straight above its centre of mass (ray cast down; the arm is not seen).

    Above the centre of mass, not the body origin: a resting object's table contact lies under its centre
    of mass, so a press there loads it through that contact and does not rock it. A pear-shaped avocado's
    mesh origin sits ~8 mm off it, and presses there rolled the fruit out from under the pad.
    Five rays (the centre and four 1 mm around it): a ray through the pole vertex of a revolved mesh can
    slip between its triangles to the table."""
    body = world.model.body(name).id
    x, y, _ = world.data.xipos[body]
    geomid = np.zeros(1, np.int32)
    groups = np.zeros(6, np.uint8)
    groups[OBJECT_GROUP] = 1
    heights = []
    for dx, dy in ((0, 0), (1e-3, 0), (-1e-3, 0), (0, 1e-3), (0, -1e-3)):
        dist = mujoco.mj_ray(world.model, world.data, np.array([x + dx, y + dy, 0.5]), np.array([0.0, 0.0, -1.0]),
                             groups, 1, -1, geomid)
        if dist >= 0 and world.model.geom_bodyid[geomid[0]] == body:
            heights.append(0.5 - dist)
    if not heights:
        raise ValueError(f"{name}: no surface of it above its centre of mass")
    return np.array([x, y, max(heights)])


def _go(world: World, position: np.ndarray, speed: float | None = None) -> None:
    controller = world.arm.controller
    limits = None if speed is None else type(controller.limits)(speed, controller.limits.linear_accel,
                                                                controller.limits.angular_speed,
                                                                controller.limits.angular_accel)
    controller.move_to(tool_down(position), limits=limits)
    while not controller.done:
        world.step(controller.control_dt * 5)


def _in_contact(reference: np.ndarray, reference_markers: np.ndarray, image: np.ndarray) -> bool:
    displacement = marker_displacement(reference_markers, detect_markers(image))
    return is_contact(ssim_volume(reference, image), displacement)


def press(world: World, name: str, frames: int = 8, max_search_mm: float = 12.0) -> Press:
    """TactEx's collection: a reference above the object, 1 mm steps down until TactEx's contact rule
    fires (SSIM ≤ 0.96 and marker displacement ≥ 2 px), then `frames` frames 0.25 mm apart from there."""
    if world.arm is None or world.tactile is None:
        raise ValueError("pressing needs a scene with the GelSight arm")
    start = world.time
    top = top_of(world, name)
    _go(world, top + [0, 0, HOVER_M])
    reference = world.tactile.frame().image
    reference_markers = detect_markers(reference)
    depth = -SEARCH_STEP_MM * 3  # start the search just above the surface
    while depth < max_search_mm:
        depth += SEARCH_STEP_MM
        _go(world, top + [0, 0, -depth / 1000], speed=0.02)
        if _in_contact(reference, reference_markers, world.tactile.frame().image):
            break
    images, depths = [], []
    for i in range(frames):
        target = depth + i * STEP_MM
        _go(world, top + [0, 0, -target / 1000], speed=0.01)
        world.step(0.05)  # let the contact settle, as the real probe pauses
        images.append(world.tactile.frame().image)
        depths.append(target)
    _go(world, top + [0, 0, HOVER_M])
    return Press(reference, images, depths, world.time - start)


def tap(world: World, name: str, speed: float = 0.1, listen_s: float = 0.4) -> np.ndarray:
    """Bring the pad down onto the object at `speed`; the contact microphone's audio (float32)."""
    if world.arm is None or world.audio is None:
        raise ValueError("tapping needs a scene with the GelSight arm")
    top = top_of(world, name)
    _go(world, top + [0, 0, 0.03])
    world.audio.read(world.arm.control_dt)  # drop what came before
    controller = world.arm.controller
    controller.move_to(tool_down(top + [0, 0, -0.002]),
                       limits=type(controller.limits)(speed, 5.0, controller.limits.angular_speed,
                                                      controller.limits.angular_accel))
    chunks = []
    t_end = world.time + 0.03 / speed + listen_s
    while world.time < t_end:
        world.step(controller.control_dt)
        chunks.append(world.audio.read(controller.control_dt))
    _go(world, top + [0, 0, 0.03])
    return np.concatenate(chunks)

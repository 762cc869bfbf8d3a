"""Scripted presses and taps with the simulated arm, on the world directly (no bus): for `tactex rig
view`, the rig benchmark and datasets. The probe that services/arm runs over the bus is the product's."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import mujoco
import numpy as np

from services.arm.backends.sim import SimConfig, profile_s
from services.arm.settings import ArmSettings
from services.segmentation.centroid import TOP_BAND_M
from services.tactile.metrics import detect_markers, is_contact, marker_displacement, ssim_volume
from sim_rig.control.cartesian import tool_down
from sim_rig.devices import pad_wrench
from sim_rig.settings import REALTIME_TACTILE_HZ, RigSettings
from sim_rig.touch import OBJECT_GROUP
from sim_rig.world import World

STEP_MM = 0.25
SEARCH_STEP_MM = 1.0
HOVER_M = 0.02
# The arm service's search also stops where the wrist force passes this (a soft fruit on its side loads the
# wrist before it moves 2 px of markers); without it, presses went on 2 mm deeper and rolled strawberries away.
CONTACT_FORCE_N: float = ArmSettings.model_fields["contact_force_n"].default
# ... and takes a move as over once its profile time has passed and the joints rest for two of the rig's
# 50 Hz state samples (services/arm/backends/sim.py), not after the controller's 1.5 s settle timeout:
# held against a fruit that long, presses rolled it out from under the pad.
STATE_DT_S = 1 / RigSettings.model_fields["arm_hz"].default
STILL_RAD_S: float = SimConfig.model_fields["still_rad_s"].default
ACCEL_MPS2: float = SimConfig.model_fields["accel_mps2"].default
FRAME_WAIT_S = 1 / REALTIME_TACTILE_HZ  # the next frame of the rig's GelSight stream (real time)


@dataclass
class Press:
    reference: np.ndarray
    frames: list[np.ndarray]
    depths_mm: list[float]  # commanded depth below the object's top
    sim_s: float
    contact: Literal["gel", "force"] | None  # what ended the search: TactEx's rule, the wrist force, or neither


def _surface_height(world: World, body: int, x: float, y: float) -> float | None:
    """Height of `body`'s surface where a ray straight down at (x, y) meets it; None where it meets something
    else or nothing (only object geoms are cast against: the arm is not seen)."""
    geomid = np.zeros(1, np.int32)
    groups = np.zeros(6, np.uint8)
    groups[OBJECT_GROUP] = 1
    dist = mujoco.mj_ray(world.model, world.data, np.array([x, y, 0.5]), np.array([0.0, 0.0, -1.0]), groups, 1, -1,
                         geomid)
    return 0.5 - dist if dist >= 0 and world.model.geom_bodyid[geomid[0]] == body else None


def top_of(world: World, name: str) -> np.ndarray:
    """The object's surface straight above its centre of mass (ray cast down; the arm is not seen).

    Above the centre of mass, not the body origin: a resting object's table contact lies under its centre
    of mass, so a press there loads it through that contact and does not rock it. A pear-shaped avocado's
    mesh origin sits ~8 mm off it, and presses there rolled the fruit out from under the pad.
    Five rays (the centre and four 1 mm around it): a ray through the pole vertex of a revolved mesh can
    slip between its triangles to the table."""
    body = world.model.body(name).id
    x, y, _ = world.data.xipos[body]
    heights = [h for dx, dy in ((0, 0), (1e-3, 0), (-1e-3, 0), (0, 1e-3), (0, -1e-3))
               if (h := _surface_height(world, body, x + dx, y + dy)) is not None]
    if not heights:
        raise ValueError(f"{name}: no surface of it above its centre of mass")
    return np.array([x, y, max(heights)])


def highest_band_of(world: World, name: str, band_m: float = TOP_BAND_M, step_m: float = 0.0015) -> np.ndarray:
    """Where the product aims a press, noise-free: the median (x, y) of the object's surface within `band_m` of
    its highest point, at that height (`services.segmentation.centroid.top` does this on camera depth).

    Not `top_of`: on a banana, an avocado, a mango or a carrot the highest band lies 4-28 mm from the top above
    the centre of mass (benchmarks.press_aim), and the product presses there (ray grid, `step_m` apart)."""
    body = world.model.body(name).id
    x0, y0, _ = world.data.xipos[body]
    reach = next(o for o in world.scene.objects if o.name == name).footprint_radius_m() + 0.01
    grid = np.arange(-reach, reach + 1e-9, step_m)
    hits = [(x0 + dx, y0 + dy, h) for dx in grid for dy in grid
            if (h := _surface_height(world, body, x0 + dx, y0 + dy)) is not None]
    if not hits:
        raise ValueError(f"{name}: no surface of it under the ray grid")
    points = np.array(hits)
    height = float(points[:, 2].max())
    near = points[points[:, 2] >= height - band_m]
    return np.array([float(np.median(near[:, 0])), float(np.median(near[:, 1])), height])


def _go(world: World, position: np.ndarray, speed: float | None = None, max_force_n: float | None = None) -> bool:
    """Move the pad to `position` and wait until the arm service would call the move over; with
    `max_force_n`, a guarded move that halts where the pad's force passes it. True when it halted so."""
    controller = world.arm.controller
    limits = None if speed is None else type(controller.limits)(speed, controller.limits.linear_accel,
                                                                controller.limits.angular_speed,
                                                                controller.limits.angular_accel)
    start = controller.site_pose(measured=True).translation()
    controller.move_to(tool_down(position), limits=limits)
    settle_after = world.time + profile_s(float(np.linalg.norm(np.asarray(position) - start)),
                                          (limits or controller.limits).linear_speed, ACCEL_MPS2)
    still = 0
    while not controller.done:
        world.step(STATE_DT_S)
        if max_force_n is not None and np.linalg.norm(pad_wrench(world.model, world.data)[0]) > max_force_n:
            controller.stop()
            return True
        at_rest = float(np.abs(world.arm.joint_state()[2]).max()) < STILL_RAD_S
        still = still + 1 if world.time >= settle_after and at_rest else 0
        if still >= 2:
            break
    return False


def _in_contact(reference: np.ndarray, reference_markers: np.ndarray, image: np.ndarray) -> bool:
    displacement = marker_displacement(reference_markers, detect_markers(image))
    return is_contact(ssim_volume(reference, image), displacement)


def press(world: World, name: str, frames: int = 8, max_search_mm: float = 12.0,
          at: np.ndarray | None = None) -> Press:
    """TactEx's collection as the arm service runs it: a reference above the object, 1 mm steps down until
    TactEx's contact rule fires (SSIM ≤ 0.96 and marker displacement ≥ 2 px) or the pad's force passes
    `CONTACT_FORCE_N` (the step halts there), then `frames` frames 0.25 mm apart from there.

    `at` is the press point (world x, y, z of the surface); default `top_of`, the top above the centre of mass."""
    if world.arm is None or world.tactile is None:
        raise ValueError("pressing needs a scene with the GelSight arm")
    start = world.time
    top = top_of(world, name) if at is None else np.asarray(at, dtype=float)
    _go(world, top + [0, 0, HOVER_M])
    reference = world.tactile.frame().image
    reference_markers = detect_markers(reference)
    depth = -SEARCH_STEP_MM * 3  # start the search just above the surface
    contact = None
    while depth < max_search_mm and contact is None:
        depth += SEARCH_STEP_MM
        if _go(world, top + [0, 0, -depth / 1000], speed=0.02, max_force_n=CONTACT_FORCE_N):
            depth = (top[2] - world.arm.controller.site_pose(measured=True).translation()[2]) * 1000
            contact = "force"
            break  # the force found contact: no frame wait, no gel check
        world.step(FRAME_WAIT_S)
        if _in_contact(reference, reference_markers, world.tactile.frame().image):
            contact = "gel"
    images, depths = [], []
    for i in range(frames):
        target = depth + i * STEP_MM
        _go(world, top + [0, 0, -target / 1000], speed=0.01)
        world.step(FRAME_WAIT_S)
        images.append(world.tactile.frame().image)
        depths.append(target)
    _go(world, top + [0, 0, HOVER_M])
    return Press(reference, images, depths, world.time - start, contact)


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

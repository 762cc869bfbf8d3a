"""TactEx-style collection on analytic gap maps: a reference, search steps until a contact rule fires,
then 8 frames 0.25 mm apart. Used where the arm is not needed (shapes without a MuJoCo body)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from services.tactile.metrics import detect_markers, is_contact, marker_displacement, ssim_volume
from sim_rig.tactile.gelsight import GelSightSim
from sim_rig.tactile.shapes import Shape

SEARCH_STEP_MM = 0.5  # finer than TactEx's 1 mm so first-contact depth is not a coarse staircase
FRAME_STEP_MM = 0.25
FRAMES = 8
MAX_PRESS_MM = 12.0
PRETRAIN_SSIM = 0.90  # Yuan et al.-style contact: SSIM against frame 0 at or below this

Rule = Literal["ssim90", "tactex"]


@dataclass
class Collected:
    reference: np.ndarray
    frames: list[np.ndarray]
    depths_mm: list[float]  # penetration past first geometric touch
    ssim: list[float]
    contact_fired: bool  # False: the rule never fired by MAX_PRESS_MM (soft or flat objects); frames start there


def _fires(rule: Rule, ref: np.ndarray, ref_markers: np.ndarray | None, image: np.ndarray) -> bool:
    ssim = ssim_volume(ref, image)
    if rule == "ssim90":
        return ssim <= PRETRAIN_SSIM
    return is_contact(ssim, marker_displacement(ref_markers, detect_markers(image)))


def collect(sim: GelSightSim, shape: Shape, shore00: float, start_gap_mm: float, rule: Rule) -> Collected:
    cfg = sim.config
    ref = sim.reference()
    ref_markers = detect_markers(ref) if rule == "tactex" else None
    depth = -start_gap_mm
    first: np.ndarray | None = None
    while depth + SEARCH_STEP_MM <= MAX_PRESS_MM:
        depth += SEARCH_STEP_MM
        image = sim.press(shape.gap_map(depth, cfg), shore00).image
        if depth > 0 and _fires(rule, ref, ref_markers, image):
            first = image  # the frame that fired is C1, as on the rig
            break
    fired = first is not None
    frames, depths = [], []
    for k in range(FRAMES):
        d = depth + k * FRAME_STEP_MM
        frames.append(first if k == 0 and first is not None else sim.press(shape.gap_map(d, cfg), shore00).image)
        depths.append(round(float(d), 4))
    return Collected(ref, frames, depths, [ssim_volume(ref, f) for f in frames], fired)

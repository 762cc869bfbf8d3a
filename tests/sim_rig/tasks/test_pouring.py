"""Pouring: the bead flow model, and the expert reaching 40 g on the scale."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim_rig.audio.events import air_column_hz
from sim_rig.tasks import TASKS
from sim_rig.tasks.pouring import PouringExpert, PouringTask
from sim_rig.tasks.pouring.cups import FIXED_CUP, HELD_CUP
from sim_rig.tasks.pouring.flow import BeadMaterial, HeldBed, flight


def test_cups_have_the_mulsa_volumes() -> None:
    assert HELD_CUP.volume_ml == pytest.approx(150, abs=1)
    assert FIXED_CUP.volume_ml == pytest.approx(250, abs=1)


def test_capacity_falls_with_tilt_and_a_fuller_cup_pours_earlier() -> None:
    bed = HeldBed(HELD_CUP.inner_radius_m, HELD_CUP.height_m, 60.0)
    tilts = np.radians(np.arange(0, 120, 5))
    caps = [bed.capacity_g(t) for t in tilts]
    assert all(a >= b for a, b in zip(caps, caps[1:], strict=False))
    full = HELD_CUP.volume_ml * 1e-6 * BeadMaterial().bulk_g_per_m3
    assert caps[0] == pytest.approx(full, rel=0.01)  # upright it holds a full cup (within the disc grid)
    onsets = [HeldBed(HELD_CUP.inner_radius_m, HELD_CUP.height_m, g).onset_tilt() for g in (60, 100, 120)]
    assert onsets[0] > onsets[1] > onsets[2]


def test_discharge_stops_at_a_fixed_tilt_and_conserves_beads() -> None:
    bed = HeldBed(HELD_CUP.inner_radius_m, HELD_CUP.height_m, 60.0)
    rng = np.random.default_rng(0)
    tilt = bed.onset_tilt() + math.radians(3)
    out = sum(bed.pour(tilt, 0.1, rng) for _ in range(200)) * bed.material.bead_mass_g
    assert out > 1.0
    assert bed.grams + out == pytest.approx(60.0, abs=1e-6)
    assert bed.pour(tilt, 0.1, rng) == 0  # settled at the repose angle: no more flow without turning
    assert bed.grams == pytest.approx(bed.capacity_g(tilt), abs=3 * bed.material.bead_mass_g)


def test_free_fall_flight() -> None:
    xy, t = flight(np.array([0.0, 0.0, 0.1]), np.array([1.0, 0.0, 0.0]), 0.0, 0.1)
    assert t == pytest.approx(math.sqrt(2 * 0.1 / 9.81))
    assert xy[0] == pytest.approx(0.1 * t)


def test_air_column_rises_as_the_fixed_cup_fills() -> None:
    pitches = [air_column_hz(FIXED_CUP.height_m - f, FIXED_CUP.inner_radius_m) for f in (0.0, 0.005, 0.01)]
    assert pitches[0] < pitches[1] < pitches[2]


@pytest.mark.slow
def test_expert_pours_40_g_onto_the_scale() -> None:
    task = PouringTask.from_variant("100", seed=0)
    obs = task.reset()
    held_start = obs.extra["held_g"]
    expert = PouringExpert(task)
    shear = [float(np.linalg.norm(obs.shear_mm))]
    while True:
        result = task.step(expert.act())
        shear.append(float(np.linalg.norm(result.observation.shear_mm)))
        if result.done:
            break
    try:
        assert result.success
        assert abs(task.landed_g() - 40.0) <= 0.5
        assert abs(result.observation.scale_g - task.landed_g()) < 0.4  # the scale weighs what landed
        assert task.spilled_g() == 0.0
        assert held_start - task.bed.grams == pytest.approx(task.landed_g(), abs=1e-6)
        assert shear[0] != pytest.approx(shear[-1], rel=0.05)  # the pads feel the cup getting lighter
        assert TASKS["pouring"].num_actions == 9
    finally:
        task.close()

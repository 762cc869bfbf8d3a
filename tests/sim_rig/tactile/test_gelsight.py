"""The simulated GelSight: determinism, hardness physics, outputs, and the unloaded frame."""

from __future__ import annotations

import numpy as np
import pytest

from services.tactile.metrics import detect_markers, marker_displacement, ssim_volume
from sim_rig.tactile import GelSightSim, default_config, setup_b
from sim_rig.tactile.shapes import Cylinder, Sphere, gap_map

CFG = default_config()


def test_deterministic_per_seed() -> None:
    gap = gap_map(Sphere(28.0), 2.0, CFG)
    a, b, c = GelSightSim(CFG, seed=7), GelSightSim(CFG, seed=7), GelSightSim(CFG, seed=8)
    np.testing.assert_array_equal(a.reference(), b.reference())
    pa, pb = a.press(gap, 60.0), b.press(gap, 60.0)
    np.testing.assert_array_equal(pa.image, pb.image)
    np.testing.assert_array_equal(pa.markers_px, pb.markers_px)
    c.reference()
    assert not np.array_equal(pa.image, c.press(gap, 60.0).image)


def test_output_shapes_and_dtypes() -> None:
    sim = GelSightSim(CFG, seed=0)
    ref = sim.reference()
    assert ref.shape == (512, 512, 3) and ref.dtype == np.uint8
    p = sim.press(gap_map(Cylinder(18.0), 1.5, CFG), 65.0)
    assert p.image.shape == (512, 512, 3) and p.image.dtype == np.uint8
    assert p.markers_px.shape == (63, 2) and p.markers_px.dtype == np.float32
    assert p.marker_displacement_px.shape == (63, 2) and p.marker_displacement_px.dtype == np.float32
    assert p.gel_depth_mm.shape == CFG.native_shape and p.gel_depth_mm.dtype == np.float32
    np.testing.assert_allclose(p.markers_px - p.marker_displacement_px, sim.rest_markers_px, atol=1e-4)
    assert p.force_n > 0.0 and 0.0 < p.gel_share < 1.0 and not p.saturated


def test_soft_and_hard_objects_deform_the_gel_differently() -> None:
    for shape in (Sphere(28.0), Cylinder(18.0)):
        gap = gap_map(shape, 2.0, CFG)
        sim = GelSightSim(CFG, seed=1)
        ref = sim.reference()
        soft, hard = sim.press(gap, 30.0), sim.press(gap, 90.0)
        assert hard.gel_depth_mm.max() > 2.5 * soft.gel_depth_mm.max()
        true_soft = np.linalg.norm(soft.marker_displacement_px, axis=1).mean()
        true_hard = np.linalg.norm(hard.marker_displacement_px, axis=1).mean()
        assert true_hard > 2.5 * true_soft
        seen_soft = marker_displacement(detect_markers(ref), detect_markers(soft.image))
        seen_hard = marker_displacement(detect_markers(ref), detect_markers(hard.image))
        assert seen_hard > seen_soft + 3.0
        assert ssim_volume(ref, hard.image) < ssim_volume(ref, soft.image) - 0.01
        assert hard.force_n > soft.force_n


def test_no_contact_gives_the_reference_up_to_noise() -> None:
    no_object = np.full(CFG.native_shape, np.inf, np.float32)
    quiet = GelSightSim(CFG.model_copy(update={"noise_sigma": (0.0, 0.0, 0.0)}), seed=2)
    p = quiet.press(no_object, 50.0)
    np.testing.assert_array_equal(p.image, quiet.reference())
    assert p.force_n == 0.0 and p.gel_depth_mm.max() == 0.0
    assert np.all(p.marker_displacement_px == 0.0)

    noisy = GelSightSim(CFG, seed=2)
    ref, frame = noisy.reference(), noisy.press(no_object, 50.0).image
    diff = frame.astype(np.int16) - ref.astype(np.int16)
    assert np.abs(diff).mean() < 3.0 and abs(diff.mean()) < 0.2
    assert ssim_volume(ref, frame) > 0.97  # above TactEx's contact threshold with a margin
    assert marker_displacement(detect_markers(ref), detect_markers(frame)) < 0.5


def test_deep_presses_saturate_at_the_gel_thickness() -> None:
    p = GelSightSim(CFG, seed=0).press(gap_map(Sphere(28.0), 6.0, CFG), 95.0)
    assert p.saturated and p.gel_depth_mm.max() <= CFG.gel_thickness_mm + 1e-5


def test_coarser_gap_grids_are_resampled() -> None:
    sim = GelSightSim(CFG, seed=0)
    fine = sim.press(gap_map(Sphere(28.0), 1.5, CFG), 70.0)
    coarse_cfg = CFG.model_copy(update={"native_shape": (120, 160)})
    coarse = sim.press(gap_map(Sphere(28.0), 1.5, coarse_cfg), 70.0)
    assert coarse.gel_depth_mm.shape == CFG.native_shape
    assert coarse.gel_depth_mm.max() == pytest.approx(fine.gel_depth_mm.max(), rel=0.02)
    assert coarse.force_n == pytest.approx(fine.force_n, rel=0.02)


def test_setup_b_is_a_different_sensor() -> None:
    a, b = GelSightSim(CFG, seed=0), GelSightSim(setup_b(), seed=0)
    ra, rb = a.reference(), b.reference()
    assert np.abs(ra.astype(int) - rb.astype(int)).mean() > 10.0
    assert len(detect_markers(rb)) == 63
    gap = gap_map(Sphere(28.0), 2.0, CFG)
    assert b.press(gap, 70.0).gel_share > a.press(gap, 70.0).gel_share  # a softer gel takes more of it


def test_an_untouched_gel_skips_the_physics_and_renders_exactly_what_it_would_give() -> None:
    """`press` without interpenetration takes the painted-once rest canvas; the physics on a zero dent must
    give the same frame, bit for bit (same seed, so the same noise)."""
    nh, nw = CFG.native_shape
    fast, full = GelSightSim(CFG, seed=3), GelSightSim(CFG, seed=3)
    for gap in (np.full((nh, nw), np.inf), np.full((nh // 4, nw // 4), 2.0)):  # nothing in range; 2 mm of air
        shortcut = fast.press(gap, 70.0)
        physics = full._loaded(np.zeros_like(gap, dtype=np.float32), 70.0, (0.0, 0.0))
        np.testing.assert_array_equal(shortcut.image, physics.image)
        np.testing.assert_array_equal(shortcut.markers_px, physics.markers_px)
        np.testing.assert_array_equal(shortcut.gel_depth_mm, physics.gel_depth_mm)
        assert shortcut.force_n == physics.force_n == 0.0
        assert shortcut.gel_share == physics.gel_share and not shortcut.saturated

"""TactEx centroid: inner mask, median of inner 3-D points, base frame — on synthetic and rendered scenes."""

from __future__ import annotations

from typing import get_args

import numpy as np
import pytest

from services.segmentation.centroid import (
    CENTROID_POINTS,
    Pinhole,
    backproject,
    band_filled_points,
    centroid,
    inner_mask,
    place,
    to_base,
    top,
)
from services.segmentation.evaluation import truth_centroid
from services.sensors.depth import median_depth

CAMERA = Pinhole(600.0, 600.0, 320.0, 240.0)


def disc(radius: float, centre: tuple[int, int] = (240, 320), shape: tuple[int, int] = (480, 640)) -> np.ndarray:
    yy, xx = np.mgrid[: shape[0], : shape[1]]
    return (yy - centre[0]) ** 2 + (xx - centre[1]) ** 2 <= radius**2


def test_inner_mask_drops_an_edge_band_and_keeps_tiny_masks() -> None:
    mask = disc(40)
    inner = inner_mask(mask, band_px=7)
    assert inner.sum() < mask.sum() and not (inner & ~mask).any()
    assert inner[240, 320] and not inner[240, 320 + 40]  # centre kept, outline gone
    assert disc(35).sum() <= inner.sum() <= disc(37.5).sum()  # the outline pixel plus 3 px of a 7 px kernel
    tiny = disc(1.5)
    assert (inner_mask(tiny, band_px=7) == tiny).all()  # nothing would survive: all pixels are used


@pytest.mark.parametrize("method", sorted(CENTROID_POINTS))
def test_centroid_ignores_edge_depth_outliers_that_a_mean_would_follow(method: str) -> None:
    mask = disc(40)
    depth = np.full(mask.shape, 0.50, np.float32)
    ring = mask & ~disc(37)
    depth[ring] = 0.80  # edge pixels seeing the table behind the object, as real sensors do
    depth[240, 320 + 39] = 0.0  # and some without a reading
    found = centroid(mask, depth, CAMERA, band_px=9, method=method)
    assert found is not None
    assert found.camera == pytest.approx([0.0, 0.0, 0.50], abs=1e-6)
    assert found.pixel == pytest.approx((320.0, 240.0))
    vs, us = np.nonzero(mask)
    naive = backproject(us.astype(float), vs.astype(float), depth[vs, us].astype(float), CAMERA).mean(0)
    assert naive[2] > 0.52  # what the edge band is there to prevent


def wedge() -> np.ndarray:
    """A carrot's outline: 200 px long, 40 px wide at its left end tapering to a point at its right."""
    yy, xx = np.mgrid[:480, :640]
    return (xx >= 220) & (xx < 420) & (np.abs(yy - 240) <= 20 * (420 - xx) / 200)


def test_band_filled_keeps_a_tapered_tip_that_dropping_the_band_loses() -> None:
    mask = wedge()
    depth = np.full(mask.shape, 0.50, np.float32)
    vs, us = np.nonzero(mask)
    filled = centroid(mask, depth, CAMERA, band_px=9, method="band_filled")
    dropped = centroid(mask, depth, CAMERA, band_px=9, method="tactex")
    assert filled is not None and dropped is not None
    assert filled.pixel == pytest.approx((np.median(us), np.median(vs)))  # every pixel counts
    assert filled.points == mask.sum()
    assert dropped.pixel[0] < np.median(us) - 3  # the tip is all band: the median slides to the thick end


def test_band_filled_points_take_the_nearest_inner_depth_and_need_one() -> None:
    mask = disc(30)
    depth = np.where(np.mgrid[:480, :640][1] < 320, 0.4, 0.6).astype(np.float32)
    depth[mask & ~inner_mask(mask, 7)] = 0.0  # no reading anywhere on the band
    us, vs, points = band_filled_points(mask, depth, CAMERA, band_px=7)
    assert len(us) == mask.sum()
    assert set(np.round(points[:, 2], 6)) == {0.4, 0.6}
    assert (points[us < 310, 2] == pytest.approx(0.4)) and (points[us > 330, 2] == pytest.approx(0.6))
    assert band_filled_points(mask, np.zeros_like(depth), CAMERA) is None


def test_the_settings_offer_every_centroid_method() -> None:
    from services.segmentation.settings import SegmentationSettings

    offered = get_args(SegmentationSettings.model_fields["centroid_method"].annotation)
    assert set(offered) == set(CENTROID_POINTS)
    assert SegmentationSettings().centroid_method in CENTROID_POINTS


def test_centroid_without_depth_is_none_and_base_frame_applies_the_transform() -> None:
    assert centroid(disc(20), np.zeros((480, 640), np.float32), CAMERA) is None
    base_T_camera = np.eye(4)
    base_T_camera[:3, :3] = [[1, 0, 0], [0, -1, 0], [0, 0, -1]]  # looking straight down
    base_T_camera[:3, 3] = [0.1, -0.4, 0.6]
    assert to_base(np.array([0.01, 0.02, 0.5]), base_T_camera) == pytest.approx([0.11, -0.42, 0.1])


@pytest.mark.slow
def test_rendered_scene_centroids_match_rig_truth_within_3_mm() -> None:
    from sim_rig.scene import generate
    from sim_rig.segmentation import TruthMasks
    from sim_rig.world import World

    world = World(generate(41, 4))
    masks = TruthMasks(world)
    try:
        world.settle(0.2)
        depth = median_depth([world.render_rgbd(noise=True)[1] for _ in range(10)])
        clean = world.render_rgbd(noise=False)[1]
        instance_map = masks.instance_map()
        base_T_camera, camera = world.camera_truth(), Pinhole(*world.intrinsics())
        tops = {t.name: t.position for t in world.truth()}
        from sim_rig.press import top_of

        above_com = {o.name: top_of(world, o.name) for o in world.scene.objects}
    finally:
        masks.close()
        world.close()
    offsets = []
    for k, obj in enumerate(world.scene.objects):
        mask = instance_map == k + 1
        found = centroid(mask, depth, camera)
        truth = truth_centroid(mask, clean, camera, base_T_camera)
        assert found is not None and truth is not None
        estimate = to_base(found.camera, base_T_camera)
        assert np.linalg.norm(estimate - truth) < 0.003, obj.name
        # the visible surface lies on the object: within its footprint, above the table
        assert np.hypot(*(estimate[:2] - np.array(tops[obj.name][:2]))) < max(obj.length_mm, obj.width_mm) / 2000
        assert 0.0 < estimate[2] < 0.12
        # the press point is the top: at its height, and near above the centre of mass (round fruit within a
        # few mm; along the ridge of a long lying one within ~12 mm), where the centroid is ~10–20 mm off
        press, truth_top = top(mask, depth, camera, base_T_camera), above_com[obj.name]
        assert abs(press[2] - truth_top[2]) < 0.003, obj.name
        assert np.hypot(*(press[:2] - truth_top[:2])) < 0.013, obj.name
        offsets.append((np.hypot(*(press[:2] - truth_top[:2])), np.hypot(*(estimate[:2] - truth_top[:2]))))
    assert np.mean([p for p, _ in offsets]) < np.mean([c for _, c in offsets]) / 2


@pytest.mark.parametrize("yaw_deg", [0.0, 60.0, 120.0])
def test_the_place_of_a_long_object_is_its_middle_and_of_a_round_one_its_top(yaw_deg: float) -> None:
    """A lying carrot's ridge peaks at its thick end: there the answer's place is the middle of the visible
    extent, near the carrot's origin; a lime's place is its top."""
    from sim_rig.scene import Scene, SceneObject
    from sim_rig.segmentation import TruthMasks
    from sim_rig.world import World

    scene = Scene(seed=3, objects=[SceneObject(kind="carrot", length_mm=180, x=-0.05, y=-0.50, yaw_deg=yaw_deg),
                                   SceneObject(kind="lime", x=-0.20, y=-0.42)])
    world = World(scene)
    masks = TruthMasks(world)
    try:
        world.settle(0.2)
        depth = median_depth(world.still_depth_frames(10))
        instance_map = masks.instance_map()
        base_T_camera, camera = world.camera_truth(), Pinhole(*world.intrinsics())
        origins = {t.name: np.array(t.position[:2]) for t in world.truth()}
    finally:
        masks.close()
        world.close()
    carrot, lime = (instance_map == k + 1 for k in range(2))
    carrot_place, carrot_top = place(carrot, depth, camera, base_T_camera), top(carrot, depth, camera, base_T_camera)
    origin = origins[scene.objects[0].name or "carrot_0"]
    assert np.hypot(*(carrot_top[:2] - origin)) > 0.03  # the thick end
    assert np.hypot(*(carrot_place[:2] - origin)) < 0.01
    assert np.array_equal(place(lime, depth, camera, base_T_camera), top(lime, depth, camera, base_T_camera))

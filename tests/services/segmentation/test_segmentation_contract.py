"""The segmentation service over a real Zenoh session with the real rig and sensors (fast mode)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from schemas.base import Transform
from schemas.perception import DetectRequest
from schemas.rig import TruthMasksQuery, TruthQuery
from schemas.sensors import ExtrinsicsUpdate
from schemas.topics import DETECT, DETECTIONS, RIG_TRUTH_GET, RIG_TRUTH_MASKS, SET_EXTRINSICS
from services.core import BadRequest, Node, NotFound, RequestTimeout
from tests.conftest import Bus, wait_alive

pytestmark = pytest.mark.slow

SCENE = "fruit_market"  # lime, lemon, tomato, kiwi, avocado, mango


def camera_truth() -> np.ndarray:
    from sim_rig.rig import scene_from_setting
    from sim_rig.world import World

    world = World(scene_from_setting(SCENE))
    try:
        return world.camera_truth()
    finally:
        world.close()


@pytest.fixture
async def stack(bus: Bus, node: Node, tmp_path: Path) -> None:
    bus.spawn("-m", "sim_rig", env={"TACTEX_RIG_MODE": "fast", "TACTEX_RIG_SCENE": SCENE, "TACTEX_RIG_CAMERA_HZ": "30"})
    bus.spawn("-m", "services.sensors", env={"TACTEX_SENSORS_CALIBRATION_DIR": str(tmp_path)})
    await wait_alive(node, "rig", timeout=30)
    await wait_alive(node, "sensors", timeout=30)


def start_segmentation(bus: Bus, backend: str, **env: str) -> None:
    bus.spawn("-m", "services.segmentation", env={"TACTEX_SEGMENTATION_BACKEND": backend, **env})


async def test_oracle_detections_of_a_known_scene_with_centroids_and_typed_errors(stack: None, bus: Bus,
                                                                                node: Node) -> None:
    masks = await node.call(RIG_TRUTH_MASKS, TruthMasksQuery(camera="table"))
    assert masks.instances.shape == (480, 640) and sorted(masks.kinds) == sorted(
        ["lime", "lemon", "tomato", "kiwi", "avocado", "mango"])
    with pytest.raises(NotFound, match="renders camera 'table'"):
        await node.call(RIG_TRUTH_MASKS, TruthMasksQuery(camera="wrist"))
    start_segmentation(bus, "oracle")
    await wait_alive(node, "segmentation", timeout=30)
    shown = node.subscribe(DETECTIONS, camera="table")

    everything = await node.call(DETECT, DetectRequest())
    assert everything.model_id == "oracle"
    assert sorted(d.label for d in everything.detections) == sorted(masks.kinds)
    for d in everything.detections:  # not calibrated yet: camera-frame centroids only
        assert d.centroid_base is None and d.centroid_camera is not None and 0.3 < d.centroid_camera.z < 1.0
        u0, v0, u1, v1 = d.box_xyxy
        assert u0 <= d.centroid_px[0] <= u1 and v0 <= d.centroid_px[1] <= v1 and d.mask[int(d.centroid_px[1]),
                                                                                          int(d.centroid_px[0])]
    assert (await shown.recv()).stamp == everything.stamp  # published for display too

    truth = camera_truth()
    await node.call(SET_EXTRINSICS, ExtrinsicsUpdate(transform=Transform(parent="base", child="camera_table",
                                                                         matrix=truth.tolist())), camera="table")
    found = await node.call(DETECT, DetectRequest(labels=["Lime", "kiwi"]))
    assert sorted(d.label for d in found.detections) == ["kiwi", "lime"]
    objects = {o.kind: o for o in (await node.call(RIG_TRUTH_GET, TruthQuery())).objects}
    for d in found.detections:
        centre, c = objects[d.label].pose.position, d.centroid_base
        assert c is not None
        assert math.hypot(c.x - centre.x, c.y - centre.y) < 0.03  # on the object's top, seen from the camera
        assert 0.0 < c.z < 0.07  # lime and kiwi are < 60 mm wide

    with pytest.raises(BadRequest, match=r"unknown label\(s\) cube, durian; known: apple, avocado"):
        await node.call(DETECT, DetectRequest(labels=["durian", "cube"]))
    with pytest.raises(BadRequest, match="watches camera 'table'"):
        await node.call(DETECT, DetectRequest(camera="wrist"))


async def test_no_camera_frames_is_a_typed_timeout(bus: Bus, node: Node) -> None:
    start_segmentation(bus, "dense", TACTEX_SEGMENTATION_FRAME_TIMEOUT_S="0.5")
    await wait_alive(node, "segmentation", timeout=30)
    with pytest.raises(RequestTimeout, match="no frame from camera 'table' within 0.5 s"):
        await node.call(DETECT, DetectRequest(labels=["lime"]))


async def test_the_shipped_model_segments_every_object_of_the_known_scene(stack: None, bus: Bus,
                                                                        node: Node) -> None:
    """Every object gets its own mask (IoU ≥ 0.5). Which kind it is named is graded per kind by the
    benchmark (docs/results/segmentation.md), where the shipped model is far from the targets."""
    start_segmentation(bus, "dense", TACTEX_SEGMENTATION_MIN_SCORE="0")
    await wait_alive(node, "segmentation", timeout=30)
    found = await node.call(DETECT, DetectRequest(), timeout=30)
    assert found.model_id == "unet-rig-v3"
    truth = await node.call(RIG_TRUTH_MASKS, TruthMasksQuery(camera="table"))
    for k, kind in enumerate(truth.kinds):
        mask = truth.instances == k + 1
        best = max((np.logical_and(d.mask, mask).sum() / np.logical_or(d.mask, mask).sum()
                    for d in found.detections), default=0.0)
        assert best >= 0.5, kind
    assert len(found.detections) <= len(truth.kinds) + 1

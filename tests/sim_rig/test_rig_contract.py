"""The rig service over a real Zenoh session: device streams, clock, scene requests, truth."""

from __future__ import annotations

import asyncio

import pytest
import yaml

from schemas.rig import GenerateScene, SceneListQuery, SceneLoad, SceneReset, TruthQuery
from schemas.topics import (
    RIG_CAMERA,
    RIG_CLOCK,
    RIG_SCENE_LIST,
    RIG_SCENE_LOAD,
    RIG_SCENE_RESET,
    RIG_TRUTH,
    RIG_TRUTH_GET,
)
from services.core import BadRequest, Node, NotFound
from sim_rig.rig import shipped_scenes
from sim_rig.scene import Scene
from tests.conftest import Bus, wait_alive

pytestmark = pytest.mark.slow


@pytest.fixture
async def rig(bus: Bus, node: Node) -> None:
    bus.spawn("-m", "sim_rig", env={"TACTEX_RIG_MODE": "fast", "TACTEX_RIG_SCENE": "fruit_market",
                                    "TACTEX_RIG_CAMERA_HZ": "30"})
    await wait_alive(node, "rig", timeout=30)


async def test_streams_carry_frames_clock_and_truth_in_sim_time(rig: None, node: Node) -> None:
    frames = node.subscribe(RIG_CAMERA, camera="table")
    clock = node.subscribe(RIG_CLOCK)
    frame = await asyncio.wait_for(frames.recv(), 20)
    assert frame.rgb.shape == (480, 640, 3) and frame.depth.shape == (480, 640)
    assert frame.intrinsics.fx == pytest.approx(615.0)
    first = await asyncio.wait_for(clock.recv(), 10)
    await asyncio.sleep(1.0)
    later = await asyncio.wait_for(clock.recv(), 10)
    assert later.sim_time_s > first.sim_time_s and later.mode == "fast"
    truth = await node.call(RIG_TRUTH_GET, TruthQuery())
    scene = Scene.load(shipped_scenes()["fruit_market"]).resolve()
    assert [o.name for o in truth.objects] == [o.name for o in scene.objects]
    assert [o.shore00 for o in truth.objects] == [o.shore00 for o in scene.objects]
    streamed = await asyncio.wait_for(node.subscribe(RIG_TRUTH).recv(), 10)
    assert streamed.scene == "fruit_market"


async def test_scene_requests(rig: None, node: Node) -> None:
    listed = await node.call(RIG_SCENE_LIST, SceneListQuery())
    assert {"fruit_market", "bananas_three_stages", "reference_cubes"} <= set(listed.scenes)

    info = await node.call(RIG_SCENE_LOAD, SceneLoad(generate=GenerateScene(seed=4, n_objects=3)))
    assert len(info.objects) == 3 and info.sim_time_s < 0.5
    reported = Scene.model_validate(yaml.safe_load(info.scene_yaml))
    assert reported == reported.resolve()  # the reported scene is complete ground truth

    info = await node.call(RIG_SCENE_LOAD, SceneLoad(name="bananas_three_stages"))
    assert info.objects == ["banana_0", "banana_1", "banana_2"]
    await asyncio.sleep(0.5)
    reset = await node.call(RIG_SCENE_RESET, SceneReset())
    assert reset.sim_time_s < 0.5

    with pytest.raises(NotFound, match="no shipped scene"):
        await node.call(RIG_SCENE_LOAD, SceneLoad(name="nope"))
    with pytest.raises(BadRequest, match="not a valid scene"):
        await node.call(RIG_SCENE_LOAD, SceneLoad(text="objects: [{kind: durian, x: 0, y: -0.4}]"))

"""The simulated arm over Zenoh: moves on the simulated clock, typed refusals, and the pad's streams."""

from __future__ import annotations

import asyncio

import numpy as np
import pytest

from schemas.base import Pose, Quaternion, Vector3
from schemas.rig import RigArmMove, RigArmStop, SceneLoad, TruthQuery
from schemas.topics import (
    RIG_ARM_MOVE,
    RIG_ARM_STATE,
    RIG_ARM_STOP,
    RIG_AUDIO,
    RIG_CAMERA,
    RIG_SCENE_LOAD,
    RIG_TACTILE,
    RIG_TRUTH_GET,
    RIG_WRENCH,
)
from services.core import BadRequest, Node
from services.tactile.metrics import ssim_volume
from tests.conftest import Bus, wait_alive

pytestmark = pytest.mark.slow
DOWN = Quaternion(w=0.0, x=1.0, y=0.0, z=0.0)  # tool z pointing down


def above(x: float, y: float, z: float) -> Pose:
    return Pose(position=Vector3(x=x, y=y, z=z), orientation=DOWN)


@pytest.fixture
async def rig(bus: Bus, node: Node) -> None:
    bus.spawn("-m", "sim_rig", env={"TACTEX_RIG_MODE": "fast", "TACTEX_RIG_SCENE": "reference_cubes"})
    await wait_alive(node, "rig", timeout=30)


async def test_pressing_a_sphere_shows_in_tactile_wrench_and_state(rig: None, node: Node) -> None:
    truth = await node.call(RIG_TRUTH_GET, TruthQuery())
    sphere = next(o for o in truth.objects if o.name == "sphere_0")
    top = sphere.pose.position.z + 0.0175  # a 35 mm sphere
    x, y = sphere.pose.position.x, sphere.pose.position.y
    moved = await node.call(RIG_ARM_MOVE, RigArmMove(pose=above(x, y, top + 0.02), tool_down=True), arm="main")
    assert moved.completed and abs(moved.tcp.position.z - (top + 0.02)) < 0.001
    frames = node.subscribe(RIG_TACTILE, sensor="gelsight")
    reference = (await asyncio.wait_for(frames.recv(), 10)).image

    await node.call(RIG_ARM_MOVE, RigArmMove(pose=above(x, y, top - 0.003), tool_down=True, speed_mps=0.01), arm="main")
    await asyncio.sleep(0.3)
    pressed = await asyncio.wait_for(frames.recv(), 10)
    assert pressed.image.shape == (512, 512, 3)
    assert ssim_volume(reference, pressed.image) < 0.96  # TactEx's contact threshold
    wrench = await asyncio.wait_for(node.subscribe(RIG_WRENCH, sensor="wrist").recv(), 10)
    assert np.linalg.norm(wrench.force) > 0.3  # the pad contact gives about 1 N/mm (sim_rig.world.pad_timeconst)
    state = await asyncio.wait_for(node.subscribe(RIG_ARM_STATE, arm="main").recv(), 10)
    assert len(state.joints.position) == 6 and not state.moving
    audio = await asyncio.wait_for(node.subscribe(RIG_AUDIO, mic="gripper").recv(), 10)
    assert audio.sample_rate == 44100 and audio.pcm.shape[1] == 1 and np.isfinite(audio.pcm).all()
    stopped = await node.call(RIG_ARM_STOP, RigArmStop(), arm="main")
    assert stopped.completed


async def test_a_move_may_ask_for_its_own_acceleration(rig: None, node: Node) -> None:
    """0.2 m straight out and back at 0.5 m/s, the tool's heading unchanged: at the controller's 1 m/s² the
    profile takes 0.90 s, at 3 m/s² 0.57 s (each move then settles)."""
    await node.call(RIG_ARM_MOVE, RigArmMove(pose=above(0.25, 0.0, 0.25), tool_down=True), arm="main")
    durations = {}
    for accel, x in ((None, 0.45), (3.0, 0.25)):
        moved = await node.call(RIG_ARM_MOVE, RigArmMove(pose=above(x, 0.0, 0.25), tool_down=True, speed_mps=0.5,
                                                         accel_mps2=accel), arm="main")
        assert moved.completed
        durations[accel] = moved.duration_s
    assert durations[3.0] < durations[None] - 0.2


async def test_a_faster_move_also_turns_faster(rig: None, node: Node) -> None:
    """90° round the base at 0.35 m radius, tool down (so its heading turns 90° too): at the working 0.25 m/s
    the turn's 1 rad/s bounds the move (2.37 s with its settling, when written), at 0.5 m/s and 2 m/s² the turn
    may go at 2 rad/s and 6 rad/s² (1.39 s). A slower move than the working speed keeps the working turn."""
    start, turned = above(0.35, 0.0, 0.25), above(0.0, -0.35, 0.25)
    durations = {}
    for speed, accel in ((None, None), (0.5, 2.0)):
        await node.call(RIG_ARM_MOVE, RigArmMove(pose=start, tool_down=True), arm="main")
        moved = await node.call(RIG_ARM_MOVE, RigArmMove(pose=turned, tool_down=True, speed_mps=speed,
                                                         accel_mps2=accel), arm="main")
        assert moved.completed and abs(moved.tcp.position.y + 0.35) < 0.001
        durations[speed] = moved.duration_s
    assert durations[0.5] < 0.65 * durations[None]


async def test_a_joint_move_may_ask_for_its_own_speed(rig: None, node: Node) -> None:
    """The move home from 90° round the base: at 0.6 of the joints' limits 1.08 s against the default 0.3's 1.86
    (when written)."""
    home = [0.0, -0.0585, -0.5302, 0.0, -0.4717, 0.0]
    turned = [-1.5708, -0.0585, -0.5302, 0.0, -0.4717, 0.0]
    durations = {}
    for scale in (None, 0.6):
        await node.call(RIG_ARM_MOVE, RigArmMove(joints=turned), arm="main")
        moved = await node.call(RIG_ARM_MOVE, RigArmMove(joints=home, joint_speed_scale=scale), arm="main")
        assert moved.completed
        durations[scale] = moved.duration_s
    assert durations[0.6] < 0.75 * durations[None]


async def test_out_of_workspace_is_refused_with_a_typed_error(rig: None, node: Node) -> None:
    with pytest.raises(BadRequest, match="WorkspaceError|workspace") as info:
        await node.call(RIG_ARM_MOVE, RigArmMove(pose=above(1.5, 0.0, 0.2)), arm="main")
    assert info.value.details["reason"] == "WorkspaceError"


async def test_scene_without_an_arm_refuses_moves(rig: None, node: Node) -> None:
    from services.core import Conflict

    await node.call(RIG_SCENE_LOAD, SceneLoad(text="arm: null\nobjects: [{kind: lime, x: -0.1, y: -0.45}]"))
    with pytest.raises(Conflict, match="no arm"):
        await node.call(RIG_ARM_MOVE, RigArmMove(pose=above(0.3, 0.0, 0.2)), arm="main")


async def test_fast_mode_renders_the_camera_slowly_while_the_arm_moves(rig: None, node: Node) -> None:
    """2 Hz (simulated) during a move and its first 0.3 s of rest (the probe's short rests between steps), then
    the at-rest rate (10 Hz in fast mode)."""
    frames = node.subscribe(RIG_CAMERA, camera="table", capacity=1000)
    states = node.subscribe(RIG_ARM_STATE, arm="main", capacity=1000)
    await asyncio.wait_for(frames.recv(), 10)  # both subscriptions match before the move starts
    await asyncio.wait_for(states.recv(), 10)
    moved = await node.call(RIG_ARM_MOVE, RigArmMove(pose=above(0.30, 0.10, 0.25), tool_down=True, speed_mps=0.05),
                            arm="main")
    assert moved.completed and moved.duration_s > 1.5
    await asyncio.sleep(1.0)  # flat out: several simulated seconds at rest
    moving = [s.stamp.t for s in _drain(states) if s.moving]
    stamps = [f.stamp.t for f in _drain(frames)]
    start, end = min(moving), max(moving)
    during = [t for t in stamps if start + 0.05 < t < end]
    resting = [t for t in stamps if end < t < end + 0.3 - 0.01]
    after = [t for t in stamps if end + 0.3 < t <= end + 0.8]
    assert len(during) <= (end - start) * 2.0 + 1
    assert len(resting) <= 1  # still 2 Hz
    assert len(after) >= 4  # 10 Hz (every 13th tick of 8 ms: 9.6 Hz) once the arm has rested 0.3 s, not 2


async def test_fast_mode_slows_the_gel_until_the_arm_settles_then_sends_the_settling_frame(rig: None,
                                                                                            node: Node) -> None:
    """5 Hz (simulated) while the joints move, at a press step's speed too; one frame stamped like the
    second at-rest state (where the sim arm driver ends its wait), then fast mode's at-rest rate, 10 Hz."""
    frames = node.subscribe(RIG_TACTILE, sensor="gelsight", capacity=1000)
    states = node.subscribe(RIG_ARM_STATE, arm="main", capacity=1000)
    await asyncio.wait_for(frames.recv(), 10)
    await asyncio.wait_for(states.recv(), 10)
    for z, speed in ((0.25, 0.08), (0.24, 0.01)):  # a move across the table, then a slow press-speed step
        _drain(frames)
        _drain(states)
        moved = await node.call(RIG_ARM_MOVE, RigArmMove(pose=above(0.30, 0.10, z), tool_down=True, speed_mps=speed),
                                arm="main")
        assert moved.completed and moved.duration_s > 0.9
        await asyncio.sleep(0.3)
        sampled = _drain(states)
        stamps = [f.stamp.t for f in _drain(frames)]
        start = min(s.stamp.t for s in sampled if s.moving)
        window = (start + 0.3, start + 0.8)  # cruising
        assert len([t for t in stamps if window[0] < t < window[1]]) / (window[1] - window[0]) <= 5.0 * 1.5
        resting = [max(abs(v) for v in s.joints.velocity) < 2e-3 for s in sampled]
        settled = next(s.stamp.t for i, s in enumerate(sampled)
                       if s.stamp.t > window[1] and resting[i] and resting[i - 1])
        assert settled in stamps  # the probe's "first frame at or after settling" is there at once
        after = [t for t in stamps if settled < t <= settled + 0.5]
        assert 4 <= len(after) <= 7  # 10 Hz (every 13th tick of 8 ms: 9.6 Hz) once settled


def _drain(sub):  # noqa: ANN001, ANN202 - any subscriber, its messages
    messages = []
    while (message := sub.try_recv()) is not None:
        messages.append(message)
    return messages


async def test_audio_comes_in_40_ms_blocks_stamped_at_their_first_sample(rig: None, node: Node) -> None:
    """25 blocks a simulated second, each holding exactly the samples up to the next block's first."""
    blocks = node.subscribe(RIG_AUDIO, mic="gripper", capacity=1000)
    await asyncio.wait_for(blocks.recv(), 10)
    await asyncio.sleep(0.5)
    got = _drain(blocks)[:20]
    assert len(got) >= 10
    for a, b in zip(got, got[1:], strict=False):
        assert b.stamp.t - a.stamp.t == pytest.approx(0.04, abs=1e-6)
        assert a.pcm.shape[0] == pytest.approx((b.stamp.t - a.stamp.t) * 44100, abs=1)

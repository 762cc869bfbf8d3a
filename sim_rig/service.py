"""The rig service loop: step physics on the simulated clock and publish what the devices would see."""

from __future__ import annotations

import asyncio

import numpy as np

from schemas.rig import RigClock, TruthQuery
from schemas.sensors import ScaleReading
from schemas.topics import (
    RIG_ARM_MOVE,
    RIG_ARM_STATE,
    RIG_ARM_STOP,
    RIG_AUDIO,
    RIG_CAMERA,
    RIG_CLOCK,
    RIG_SCALE,
    RIG_SCENE_LIST,
    RIG_SCENE_LOAD,
    RIG_SCENE_RESET,
    RIG_TACTILE,
    RIG_TRUTH,
    RIG_TRUTH_GET,
    RIG_TRUTH_MASKS,
    RIG_WRENCH,
)
from services.core import Node
from sim_rig.arm_service import ArmService
from sim_rig.rig import Rig, due
from sim_rig.segmentation import TruthMasksResponder
from sim_rig.settings import RigSettings
from sim_rig.settle import SettleWatch

# A request reaches the loop as a callback that starts its handler as a task, which runs only on the loop's
# next iteration; a move the tick just ended resumes its handler a few callbacks later. Yielding once per tick
# made each of them wait a whole tick per hop. From the arm's move request to its handler, median over the 88
# press and search steps of one scene per scenario: 8.7 ms with one yield, 5.5 with three (~3 of it is the
# trip over the router). An idle yield costs ~4 µs against a ~1-3 ms tick.
FAST_YIELDS_PER_TICK = 3


async def main(node: Node, settings: RigSettings | None = None) -> None:
    settings = settings or RigSettings()
    rig = Rig(settings)

    async def truth_now(_: TruthQuery):  # noqa: ANN202 - the reply type is the query's
        return rig.truth()

    node.serve(RIG_SCENE_LOAD, rig.load)
    node.serve(RIG_SCENE_RESET, rig.reset)
    node.serve(RIG_SCENE_LIST, rig.list)
    node.serve(RIG_TRUTH_GET, truth_now)
    node.serve(RIG_TRUTH_MASKS, TruthMasksResponder(rig).answer)
    arm = ArmService(lambda: rig.world, settings.arm)
    node.serve(RIG_ARM_MOVE, arm.move, arm=settings.arm)
    node.serve(RIG_ARM_STOP, arm.stop, arm=settings.arm)
    arm_state = node.publisher(RIG_ARM_STATE, arm=settings.arm)
    tactile = node.publisher(RIG_TACTILE, sensor=settings.tactile_sensor)
    wrench = node.publisher(RIG_WRENCH, sensor=settings.wrench_sensor)
    audio = node.publisher(RIG_AUDIO, mic=settings.mic)
    camera = node.publisher(RIG_CAMERA, camera=settings.camera)
    clock = node.publisher(RIG_CLOCK)
    truth = node.publisher(RIG_TRUTH)
    scale = node.publisher(RIG_SCALE, scale="table")
    node.set_health_check(lambda: ("ok", {"scene": rig.world.scene.name, "sim_time_s": round(rig.world.time, 3),
                                          "mode": settings.mode, "rtf": round(rig.real_time_factor(), 2)}))
    last: dict[str, float | None] = dict.fromkeys(["camera", "clock", "truth", "scale", "arm", "tactile", "wrench",
                                                   "moved"])
    world = rig.world
    settle = SettleWatch(settings.still_rad_s)
    settle_frames = settings.tactile_hz_moving < settings.tactile_hz  # a slowed stream catches up on settling
    block: list[np.ndarray] = []  # the mic's samples since the last audio block, and that block's start
    block_start = world.time
    while True:
        if rig.world is not world:  # a scene was loaded: streams start over on the new clock
            world, last, settle = rig.world, dict.fromkeys(last), SettleWatch(settings.still_rad_s)
            block, block_start = [], world.time
        world.step(settings.control_dt_s)
        now = world.time
        arm.after_tick()
        moving = world.arm is not None and not world.arm.controller.done  # fast mode slows the camera then
        if moving:
            last["moved"] = now
        resting = not moving and (last["moved"] is None or now - last["moved"] >= settings.camera_rest_after_s)
        just_settled = False
        if world.arm is not None:
            if due(now, last["arm"], settings.arm_hz):
                state = arm.state(rig.stamp("base"))
                arm_state.put(state)
                just_settled = settle.sample(state.joints.velocity)
                last["arm"] = now
            if world.tactile is not None and due(now, last["wrench"], settings.arm_hz):  # the pad's wrench
                wrench.put(arm.wrench(rig.stamp(settings.wrench_sensor), settings.wrench_sensor))
                last["wrench"] = now
        camera_hz = settings.camera_hz if resting else settings.camera_hz_moving
        tactile_hz = settings.tactile_hz if settle.settled else settings.tactile_hz_moving
        if world.tactile is not None and ((settle_frames and just_settled) or due(now, last["tactile"], tactile_hz)):
            tactile.put(arm.tactile(rig.stamp(settings.tactile_sensor), settings.tactile_sensor))
            last["tactile"] = now
        if world.audio is not None:  # synthesised every tick (its contact windows are ticks), sent in blocks
            block.append(world.audio.read(settings.control_dt_s))
            if due(now, block_start, settings.audio_hz):
                audio.put(arm.audio(rig.stamp(settings.mic, t=block_start), settings.mic, np.concatenate(block)))
                block, block_start = [], now
        if due(now, last["camera"], camera_hz):
            camera.put(rig.camera_frame())
            last["camera"] = now
        if due(now, last["clock"], settings.clock_hz):
            clock.put(RigClock(stamp=rig.stamp(), sim_time_s=now, mode=settings.mode,
                               real_time_factor=rig.real_time_factor()))
            last["clock"] = now
        if world.scene.scale is not None and due(now, last["scale"], settings.scale_hz):
            scale.put(ScaleReading(stamp=rig.stamp("scale"), scale="table", grams=world.scale_grams()))
            last["scale"] = now
        if due(now, last["truth"], settings.truth_hz):
            truth.put(rig.truth())
            last["truth"] = now
        if settings.mode == "realtime":  # wait for the wall clock
            await asyncio.sleep(max(rig.wall_lead_s(), 0.0))
        else:  # only yield, so requests are answered between ticks
            for _ in range(FAST_YIELDS_PER_TICK):
                await asyncio.sleep(0)

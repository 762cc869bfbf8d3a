"""Rig benchmark: camera and tactile frame rates, the probe's real-time factor, one press's wall time, the
wall time of a rig tick with the arm at rest and moving.

    python -m benchmarks.rig        # or: make bench-rig

Prints a table, then one JSON object as the last line, and writes docs/results/rig.md and rig.json.
"""

from __future__ import annotations

import json
import os
import time

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402

from services.core import reports as results  # noqa: E402
from sim_rig.press import press, top_of  # noqa: E402
from sim_rig.rig import scene_from_setting  # noqa: E402
from sim_rig.world import World  # noqa: E402

TARGETS = {"rgbd_fps": 60.0, "tactile_fps": 50.0, "probe_rtf": 5.0, "press_s": 0.5}


def rgbd_fps(world: World, n: int = 120) -> float:
    world.render_rgbd()  # warm-up: GL context, buffers
    started = time.perf_counter()
    for _ in range(n):
        world.render_rgbd(reuse=False)  # the renderer's own rate (a still scene would reuse one render)
    return n / (time.perf_counter() - started)


def tactile_fps(world: World, n: int = 100) -> float:
    """Frames/s of the GelSight device with the pad pressed into an object (ray cast + render)."""
    world.tactile.frame()
    started = time.perf_counter()
    for _ in range(n):
        world.tactile.frame()
    return n / (time.perf_counter() - started)


def press_wall_s(world: World, repeats: int = 5) -> float:
    """Wall time of the tactile work of one press: a reference and 8 frames (median of repeats)."""
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        world.tactile.reference()
        for _ in range(9):
            world.tactile.frame()
        times.append(time.perf_counter() - started)
    return float(np.median(times))


TICK_S = 0.008  # the rig's default control_dt_s
MOVE_TARGETS = ([0.30, -0.10, 0.25], [0.35, -0.20, 0.30], [0.25, -0.30, 0.20])  # transit moves above the table


def tick_ms(world: World, moving: bool, ticks: int = 300) -> float:
    """Wall ms of one rig tick of world time (controller, physics, contact audio; no rendering): with the arm at
    rest, or on transit moves, where the IK runs every 4 ms control step."""
    from sim_rig.control.cartesian import tool_down

    controller, spent, done, i = world.arm.controller, 0.0, 0, 0
    while done < ticks:
        if moving and controller.done:
            controller.move_to(tool_down(MOVE_TARGETS[i % len(MOVE_TARGETS)]))
            i += 1
        started = time.perf_counter()
        world.step(TICK_S)
        spent += time.perf_counter() - started
        done += 1
    return 1000 * spent / ticks


def main() -> int:
    world = World(scene_from_setting("fruit_market"))
    world.settle(0.5)
    camera = rgbd_fps(world)
    name = world.scene.objects[0].name
    started = time.perf_counter()
    result = press(world, name)  # the whole probe in fast mode: hover, search, 8 frames, retract
    probe_wall = time.perf_counter() - started
    # Hold the pad in the last pressed pose for the tactile figures.
    top = top_of(world, name)
    from sim_rig.control.cartesian import tool_down

    world.arm.controller.move_to(tool_down(top + [0, 0, -result.depths_mm[-1] / 1000]))
    while not world.arm.controller.done:
        world.step(0.02)
    figures = {
        "rgbd_fps": round(camera, 1),
        "tactile_fps": round(tactile_fps(world), 1),
        "probe_rtf": round(result.sim_s / probe_wall, 2),
        "probe_sim_s": round(result.sim_s, 2),
        "probe_wall_s": round(probe_wall, 2),
        "press_s": round(press_wall_s(world), 3),
    }
    # last, since they move the arm: transit moves from the pressed pose, then at rest where the last one ended
    figures["move_tick_ms"] = round(tick_ms(world, moving=True), 3)
    while not world.arm.controller.done:
        world.step(TICK_S)
    figures["rest_tick_ms"] = round(tick_ms(world, moving=False), 3)
    passed = {k: (figures[k] < v if k == "press_s" else figures[k] >= v) for k, v in TARGETS.items()}
    rows = [("metric", "measured", "target", "result"),
            ("RGB-D frames/s (640x480, noise on)", f"{figures['rgbd_fps']}", ">= 60", ""),
            ("tactile frames/s (512x512, in contact)", f"{figures['tactile_fps']}", ">= 50", ""),
            ("probe real-time factor (fast mode)", f"{figures['probe_rtf']}x", ">= 5x", ""),
            ("  probe: simulated / wall s", f"{figures['probe_sim_s']} / {figures['probe_wall_s']}", "", "info"),
            ("one 8-frame press, tactile work (s)", f"{figures['press_s']}", "< 0.5", ""),
            ("rig tick (8 ms simulated), arm at rest / moving (wall ms)",
             f"{figures['rest_tick_ms']} / {figures['move_tick_ms']}", "", "info")]
    for i, key in enumerate(["rgbd_fps", "tactile_fps", "probe_rtf"], start=1):
        rows[i] = (*rows[i][:3], "PASS" if passed[key] else "FAIL")
    rows[5] = (*rows[5][:3], "PASS" if passed["press_s"] else "FAIL")
    figures["passed"] = passed
    print(results.format_table(rows))
    results.save("rig", rows, figures, f"probe of {name} in scene fruit_market; MuJoCo rendering via EGL")
    print(json.dumps(figures))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

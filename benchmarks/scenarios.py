"""The TactEx pipeline benchmark: scenarios Sc1–Sc4 (paper Table 1) end to end on the rig.

    python -m benchmarks.scenarios [--scenes 10] [--seed 0] [--segmentation dense]
    # writes docs/results/scenarios.md and scenarios.json

Everything runs as a user runs it: `tactex up` (router, rig in fast mode, sensors, segmentation, arm,
tactile, llm, orchestrator, gateway), the camera calibrated first with `tactex calibrate`, then per
case a generated scene is loaded, the question submitted as a job, and the finished job graded against
the scene (services/orchestrator/scenarios.py). Latency breakdown as in the paper's Table 4, over the
succeeded trials, in wall time here and in robot time (the arm's stages in simulated time).
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

import yaml

from schemas.analysis import AnalysisRequest
from schemas.jobs import TERMINAL_STATES, JobQuery, JobStatus
from schemas.rig import SceneLoad
from schemas.topics import JOB_GET, JOB_SUBMIT, RIG_SCENE_LOAD
from services.core import reports as results
from services.core.stack import TACTEX, local_stack
from services.orchestrator.scenarios import SCENARIOS, Grade, ScenarioCase, build, grade, reading_errors

STAGES = ("centroid_s", "tactile_collection_s", "movement_s", "tactile_prediction_s", "rest_s", "total_s")
TARGET_SL = {"Sc1": 0.95, "Sc2": 0.95, "Sc3": 0.95, "Sc4": 0.90}
TARGET_WALL_PER_OBJECT_S, TARGET_ROBOT_PER_OBJECT_S = 2.0, 15.0


def calibrate(workdir: Path) -> None:
    """The camera's extrinsics by hand-eye calibration on the rig, where the sensors service reads them."""
    out = workdir / "calibration" / "camera_table_extrinsics.json"
    subprocess.run([str(TACTEX), "calibrate", "--poses", "40", "--out", str(out)], check=True,
                   stdout=subprocess.DEVNULL, env={"MUJOCO_GL": "egl", **os.environ})


async def run_case(node, case: ScenarioCase, timeout_s: float) -> JobStatus:  # noqa: ANN001
    scene_text = yaml.safe_dump(case.scene.model_dump(mode="json"), sort_keys=False)
    await node.call(RIG_SCENE_LOAD, SceneLoad(text=scene_text))
    submitted = await node.call(JOB_SUBMIT, AnalysisRequest(text=case.question))
    deadline = time.monotonic() + timeout_s
    while True:
        job = await node.call(JOB_GET, JobQuery(job_id=submitted.job_id))
        if job.state in TERMINAL_STATES or time.monotonic() > deadline:
            return job
        await asyncio.sleep(0.1)


def _mean_std(values: list[float]) -> str:
    if not values:
        return "-"
    return f"{statistics.mean(values):.2f}±{statistics.pstdev(values):.2f}"


async def run(args: argparse.Namespace) -> dict:
    workdir = Path(args.workdir)
    shutil.rmtree(workdir, ignore_errors=True)
    calibrate(workdir)
    grades: dict[str, list[Grade]] = {s: [] for s in SCENARIOS}
    times: dict[str, dict[str, list[dict[str, float]]]] = {s: {"wall": [], "robot": []} for s in SCENARIOS}
    pressed: dict[str, list[int]] = {s: [] for s in SCENARIOS}
    env = {"TACTEX_SEGMENTATION_BACKEND": args.segmentation}
    async with local_stack(workdir, robot="scenarios", env=env) as stack:
        for scenario in SCENARIOS:
            for i in range(args.scenes):
                case = build(scenario, args.seed + i)
                job = await run_case(stack.node, case, args.timeout)
                got = grade(case, job.answer, job.error.message if job.error else job.state)
                grades[scenario].append(got)
                status = "ok" if got.success else "FAIL " + "; ".join(got.failures)
                print(f"{scenario} seed {case.seed}: {got.succeeded}/{got.objects} {status}", flush=True)
                timings = job.answer.timings if job.answer else None
                if got.success and timings is not None:
                    times[scenario]["wall"].append(timings.wall.model_dump())
                    times[scenario]["robot"].append(timings.robot.model_dump())
                    pressed[scenario].append(timings.objects_pressed)
    return summarise(grades, times, pressed, args)


def summarise(grades: dict[str, list[Grade]], times: dict, pressed: dict, args: argparse.Namespace) -> dict:
    sl = {s: round(sum(g.success for g in gs) / len(gs), 3) for s, gs in grades.items()}
    ol = {s: round(sum(g.succeeded for g in gs) / max(sum(g.objects for g in gs), 1), 3) for s, gs in grades.items()}
    objects = sum(sum(p) for p in pressed.values())
    wall_total = sum(t["total_s"] for s in SCENARIOS for t in times[s]["wall"])
    robot_total = sum(t["total_s"] for s in SCENARIOS for t in times[s]["robot"])
    figures = {
        "sl_sr": sl, "ol_sr": ol,
        "wall_s_per_object": round(wall_total / objects, 2) if objects else None,
        "robot_s_per_object": round(robot_total / objects, 2) if objects else None,
        "latency": {s: {clock: {k: round(statistics.mean([t[k] for t in times[s][clock]]), 3) if times[s][clock]
                                else None for k in STAGES} for clock in ("wall", "robot")} for s in SCENARIOS},
        "reading_error_by_band": reading_errors([g for gs in grades.values() for g in gs]),
        "scenes_per_scenario": args.scenes, "seed": args.seed, "segmentation": args.segmentation,
        "failures": {s: [f"seed {g.seed}: {'; '.join(g.failures)}" for g in gs if not g.success]
                     for s, gs in grades.items()},
    }
    figures["passed"] = {
        "sl_sr": all(sl[s] >= TARGET_SL[s] for s in SCENARIOS),
        "wall_s_per_object": figures["wall_s_per_object"] is not None
        and figures["wall_s_per_object"] <= TARGET_WALL_PER_OBJECT_S,
        "robot_s_per_object": figures["robot_s_per_object"] is not None
        and figures["robot_s_per_object"] <= TARGET_ROBOT_PER_OBJECT_S}
    rows = [("metric", *SCENARIOS, "target")]
    rows.append(("SL-SR", *(f"{sl[s]:.2f}" for s in SCENARIOS), "0.95 / 0.95 / 0.95 / 0.90"))
    rows.append(("OL-SR", *(f"{ol[s]:.2f}" for s in SCENARIOS), ""))
    for clock in ("wall", "robot"):
        for stage in STAGES:
            rows.append((f"{stage[:-2].replace('_', ' ')} ({clock}, s)",
                         *(_mean_std([t[stage] for t in times[s][clock]]) for s in SCENARIOS), ""))
    rows.append(("objects pressed (succeeded trials)", *(str(sum(pressed[s])) for s in SCENARIOS), ""))
    print(results.format_table(rows))
    bands = [("true Shore 00", "readings", "mean error", "RMSE")]
    bands += [(b["band"], str(b["n"]), f"{b['mean_error']:+.2f}", f"{b['rmse']:.2f}")
              for b in figures["reading_error_by_band"]]
    print(results.format_table(bands))
    print(f"wall s per object {figures['wall_s_per_object']} (target <= {TARGET_WALL_PER_OBJECT_S:g}); "
          f"robot s per object {figures['robot_s_per_object']} (target <= {TARGET_ROBOT_PER_OBJECT_S:g})")
    notes = (f"{args.scenes} generated scenes per scenario (seeds {args.seed}…{args.seed + args.scenes - 1}), "
             f"segmentation backend `{args.segmentation}`, rig in fast mode, camera calibrated by `tactex calibrate "
             f"--poses 40`. Latencies: mean±std over the succeeded trials; robot time counts the arm's stages in "
             f"simulated time. Wall s per object {figures['wall_s_per_object']}, robot s per object "
             f"{figures['robot_s_per_object']}.\n\nThe hardness readings against rig truth, every target found where "
             f"it is, all scenarios (measured minus true Shore 00):\n\n{results.markdown_table(bands)}")
    results.save("scenarios", rows, figures, notes)
    return figures


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", type=int, default=10, help="generated scenes per scenario")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--segmentation", default="dense", help="segmentation backend (dense, oracle, …)")
    parser.add_argument("--timeout", type=float, default=300.0, help="seconds per job")
    parser.add_argument("--workdir", default="var/bench/scenarios")
    args = parser.parse_args()
    figures = asyncio.run(run(args))
    print(json.dumps(figures))
    return 0


if __name__ == "__main__":
    sys.exit(main())

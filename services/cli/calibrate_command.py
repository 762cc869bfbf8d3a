"""`tactex calibrate`: eye-to-hand calibration of the table camera with the ChArUco board on the arm."""

from __future__ import annotations

import json
import os
import time
from pathlib import Path
from typing import Annotated, Literal

import typer


def calibrate(
    poses: Annotated[int, typer.Option(help="random board poses to visit")] = 40,
    seed: Annotated[int, typer.Option(help="seed of the pose sampler")] = 0,
    backend: Annotated[str, typer.Option(help="world: the rig in this process; bus: the arm and sensors "
                                              "services over Zenoh")] = "world",
    out: Annotated[Path | None, typer.Option(help="where to store base_T_camera (schemas.base.Transform JSON); "
                                            "default: the sensors service's store, so it picks it up at "
                                            "start (TACTEX_SENSORS_CALIBRATION_DIR)")] = None,
    resolution: Annotated[str, typer.Option(help="world backend: camera resolution")] = "1280x720",
    arm: Annotated[str, typer.Option(help="bus backend: arm instance")] = "main",
    camera: Annotated[str, typer.Option(help="camera instance")] = "table",
    results: Annotated[bool, typer.Option(help="also write docs/results/calibration.md and .json")] = False,
) -> None:
    """Move the board through random poses, detect it, solve hand-eye, store and print the result.

    With the world backend the rig's truth is known, so the error against it is printed too. The last
    line is one JSON object: rotation_error_deg, translation_error_mm (null on the bus), poses_used,
    poses_skipped, residuals.
    """
    if backend not in ("world", "bus"):
        raise typer.BadParameter("backend is 'world' or 'bus'")
    os.environ.setdefault("MUJOCO_GL", "egl")  # before anything imports mujoco
    from services.core.runtime import run_loop

    if out is None:
        from services.sensors.calibration import ExtrinsicsStore
        from services.sensors.settings import SensorsSettings

        out = ExtrinsicsStore(SensorsSettings().calibration_dir).path(camera)
    raise typer.Exit(run_loop(_calibrate(poses, seed, backend, out, resolution, arm, camera,  # type: ignore[arg-type]
                                         results)))


async def _calibrate(n: int, seed: int, backend: Literal["world", "bus"], out: Path, resolution: str, arm: str,
                     camera: str, write_results: bool = False) -> int:
    from services.calibration import (
        BusDriver,
        CalibrationRun,
        ViewBox,
        WorldDriver,
        sample_board_poses,
        save_transform,
    )
    from services.calibration.geometry import rotation_angle_deg, translation_mm
    from sim_rig.scene import CameraSpec, Scene

    started = time.perf_counter()
    world = node = None
    if backend == "world":
        from sim_rig.world import World

        world = World(Scene(camera={"resolution": resolution}, arm_tool="charuco", objects=[]))
        driver = WorldDriver(world)
        box = ViewBox.from_camera_spec(world.scene.camera, world.intrinsics())
    else:
        from services.core import CoreSettings, Node

        node = Node("calibration", CoreSettings(), announce=False)
        driver = BusDriver(node, arm=arm, camera=camera)
        box = ViewBox.from_camera_spec(CameraSpec())  # the camera's nominal mounting, not its calibration
    try:
        sampled = sample_board_poses(box, n, seed, driver.ik)
        print(f"{len(sampled)} reachable board poses sampled (seed {seed}, backend {backend})")
        run = CalibrationRun(driver, camera=camera, on_pose=lambda record: print(record.line(), flush=True))
        try:
            report = await run.run(sampled)
        except ValueError as exc:  # too few views to solve with
            print(f"error: {exc}")
            return 1
        result, transform = report.result, report.transform
        assert result is not None and transform is not None
        save_transform(transform, out)
        print(f"poses used {report.used}, skipped {report.skipped} "
              f"({sum(p.status == 'not detected' for p in report.poses)} not detected, "
              f"{sum(p.status == 'unreachable' for p in report.poses)} unreachable)")
        for name, res in result.candidates.items():
            print(f"{name}: median residual {res.median_rotation_deg:.4f} deg, {res.median_translation_mm:.3f} mm")
        print(f"kept {result.method}; base_T_camera stored in {out}")
        if report.published is not None:
            print(f"published as the extrinsics of camera {camera!r}")
        rot_err = trans_err = None
        if world is not None:
            truth = world.camera_truth()
            rot_err = rotation_angle_deg(result.base_T_camera, truth)
            trans_err = translation_mm(result.base_T_camera, truth)
            print(f"error against the rig's truth: rotation {rot_err:.4f} deg, translation {trans_err:.3f} mm")
        figures = {
            "rotation_error_deg": None if rot_err is None else round(rot_err, 5),
            "translation_error_mm": None if trans_err is None else round(trans_err, 4),
            "poses_used": report.used, "poses_skipped": report.skipped,
            "residual_rotation_deg": transform.residual_rotation_deg,
            "residual_translation_mm": transform.residual_translation_mm,
            "method": result.method, "seconds": round(time.perf_counter() - started, 2)}
        if write_results:
            from services.core import reports

            rows = [("figure", "value", "target"),
                    ("rotation error vs truth (deg)", str(figures["rotation_error_deg"]), "< 0.5"),
                    ("translation error vs truth (mm)", str(figures["translation_error_mm"]), "< 2"),
                    ("poses used / skipped", f"{report.used} / {report.skipped}", ""),
                    ("median residual (deg / mm)", f"{transform.residual_rotation_deg} / "
                     f"{transform.residual_translation_mm}", ""),
                    ("method", str(result.method), "")]
            reports.save("calibration", rows, figures, f"backend {backend}, {n} poses, seed {seed}")
        print(json.dumps(figures))
        return 0
    finally:
        await driver.close()
        if world is not None:
            world.close()
        if node is not None:
            node.close()

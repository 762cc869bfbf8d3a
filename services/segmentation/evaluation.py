"""Held-out evaluation on generated rig scenes of 1–6 objects (never a training seed).

Per scene: 10 noisy depth frames → per-pixel median (as DEPTH_FILTERED), the backend's detections
with TactEx centroids, graded against rig truth. Truth of an object:
- mask: the exact MuJoCo segmentation of the table camera;
- centroid: the coordinate-wise median of its *visible surface* — the noise-free depth of every pixel
  of its exact mask, back-projected and mapped with the true base_T_camera. That is the point TactEx's
  method estimates (the probe descends onto what the camera sees), so the error measures the method's
  and the backend's approximations: mask errors, the edge band, depth noise.
A truth object is *found* when a detection of its kind overlaps it with IoU ≥ 0.5, and a *success*
when, in addition, its base-frame centroid is within 5 mm of truth (the tolerance TactEx allowed a press,
seed §2.3.5). Timing covers backend + centroids per frame on this CPU (the depth median is the sensors
service's). Extrinsics are the rig's true ones: calibration error is the calibration benchmark's subject.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Container
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from schemas.base import Vector3
from services.core import reports
from services.segmentation.backends import BackendContext, make_backend
from services.segmentation.centroid import DEFAULT_CENTROID, Pinhole, backproject, to_base
from services.segmentation.dataset import SETTLE_S, scene_for
from services.segmentation.detector import describe
from services.segmentation.metrics import mask_iou
from services.segmentation.settings import SegmentationSettings
from services.segmentation.store import MODELS_DIR, update_card
from services.sensors.depth import median_depth
from sim_rig.objects.catalogue import PRODUCE
from sim_rig.segmentation import TruthMasks
from sim_rig.world import World

TARGETS = {"miou": 0.90, "centroid_error_mm": 3.0, "success_per_kind": 0.97, "ms_per_frame": 300.0}
MATCH_IOU, SUCCESS_MM = 0.5, 5.0


@dataclass(frozen=True)
class EvalConfig:
    backends: tuple[str, ...] = ("dense", "oracle")  # each sees the same rendered frames
    # each backend's instances get centroids by every method; rows of a method other than the first are
    # named backend/method (timing covers the first)
    centroid_methods: tuple[str, ...] = (DEFAULT_CENTROID, "tactex")
    model_dir: Path | None = None
    scenes: int = 60
    seed: int = 9
    depth_frames: int = 10
    threads: int = 1


@dataclass
class ObjectResult:
    kind: str
    iou: float
    error_mm: float | None  # None when not found
    centre_xy_mm: float | None  # horizontal offset of the centroid from the object's body centre
    top_xy_mm: float | None = None  # the same for the press point (Detection.top_base)
    place_xy_mm: float | None = None  # the same for where the answer says it is (Detection.place_base)

    @property
    def success(self) -> bool:
        return self.error_mm is not None and self.error_mm <= SUCCESS_MM


@dataclass
class EvalResult:
    config: EvalConfig
    backend: str
    model_id: str
    objects: list[ObjectResult] = field(default_factory=list)
    false_positives: int = 0
    frame_ms: list[float] = field(default_factory=list)


def truth_centroid(mask: np.ndarray, clean_depth: np.ndarray, camera: Pinhole, base_T_camera: np.ndarray,
                   ) -> np.ndarray | None:
    vs, us = np.nonzero(mask & (clean_depth > 0))
    if len(vs) == 0:
        return None
    points = backproject(us.astype(np.float64), vs.astype(np.float64), clean_depth[vs, us].astype(np.float64), camera)
    return to_base(np.median(points, axis=0), base_T_camera)


def _settings(config: EvalConfig, backend: str) -> SegmentationSettings:
    overrides: dict = {"backend": backend, "threads": config.threads}
    if config.model_dir is not None:
        overrides["model_dir"] = config.model_dir
    return SegmentationSettings(**overrides)


@dataclass(frozen=True)
class Frame:
    """One held-out scene as the service would see it, with its truth."""

    rgb: np.ndarray
    depth: np.ndarray  # median of the noisy frames
    clean: np.ndarray  # noise-free depth, for the truth centroids
    instances: np.ndarray
    kinds: list[str]
    centres: list[tuple[float, float, float]]
    base_T_camera: np.ndarray
    camera: Pinhole


def capture(world: World, masks: TruthMasks, depth_frames: int) -> Frame:
    """The settled `world` as the service would see it, with its truth."""
    frames = [world.render_rgbd(noise=True) for _ in range(depth_frames)]
    return Frame(frames[-1][0], median_depth([d for _, d in frames]), world.render_rgbd(noise=False)[1],
                 masks.instance_map(), masks.kinds, [t.position for t in world.truth()], world.camera_truth(),
                 Pinhole(*world.intrinsics()))


def render_frame(seed: int, index: int, depth_frames: int) -> Frame:
    world = World(scene_for(seed, index))
    masks = TruthMasks(world)
    try:
        world.settle(SETTLE_S)
        return capture(world, masks, depth_frames)
    finally:
        masks.close()
        world.close()


def best_match(detections: list, mask: np.ndarray, kind: str, used: Container[int] = ()) -> tuple[float, int]:
    """(IoU, index) of the unused detection of `kind` that overlaps `mask` most; (0.0, -1) when there is none."""
    return max(((mask_iou(d.mask, mask), j) for j, d in enumerate(detections) if d.label == kind and j not in used),
               default=(0.0, -1))


def _off_centre_mm(point: Vector3 | None, centre: tuple[float, float, float]) -> float | None:
    return None if point is None else float(np.hypot(point.x - centre[0], point.y - centre[1]) * 1000)


def grade(result: EvalResult, frame: Frame, detections: list) -> None:
    """Match each truth object to its best same-kind detection and record IoU, error, offset."""
    used: set[int] = set()
    for k, kind in enumerate(frame.kinds):
        mask = frame.instances == k + 1
        iou, j = best_match(detections, mask, kind, used)
        truth = truth_centroid(mask, frame.clean, frame.camera, frame.base_T_camera)
        if iou < MATCH_IOU or truth is None or detections[j].centroid_base is None:
            result.objects.append(ObjectResult(kind, iou, None, None))
            continue
        used.add(j)
        c = detections[j].centroid_base
        estimate = np.array([c.x, c.y, c.z])
        centre = frame.centres[k]
        result.objects.append(ObjectResult(kind, iou, float(np.linalg.norm(estimate - truth) * 1000),
                                           _off_centre_mm(c, centre), _off_centre_mm(detections[j].top_base, centre),
                                           _off_centre_mm(detections[j].place_base, centre)))
    result.false_positives += len(detections) - len(used)


def run_evaluation(config: EvalConfig) -> list[EvalResult]:
    current: dict[str, tuple[np.ndarray, list[str]]] = {}
    settings = {name: _settings(config, name) for name in config.backends}
    backends = {name: make_backend(name, BackendContext(settings[name], truth=lambda: current["truth"]))
                for name in config.backends}
    first, *others = config.centroid_methods
    results = {(name, method): EvalResult(config, name if method == first else f"{name}/{method}", b.model_id)
               for name, b in backends.items() for method in config.centroid_methods}
    labels = sorted(PRODUCE)
    try:
        for index in range(config.scenes):
            frame = render_frame(config.seed, index, config.depth_frames)
            current["truth"] = (frame.instances, frame.kinds)
            for name, backend in backends.items():
                band = settings[name].edge_band_px
                started = time.perf_counter()
                instances = backend.detect(frame.rgb, frame.depth, labels, frame.camera)
                detections = describe(instances, frame.depth, frame.camera, frame.base_T_camera, band, first)
                results[name, first].frame_ms.append((time.perf_counter() - started) * 1000)
                grade(results[name, first], frame, detections)
                for method in others:
                    grade(results[name, method], frame,
                          describe(instances, frame.depth, frame.camera, frame.base_T_camera, band, method))
    finally:
        for backend in backends.values():
            backend.close()
    return list(results.values())


def summary(result: EvalResult) -> dict:
    def block(objects: list[ObjectResult]) -> dict:
        errors = [o.error_mm for o in objects if o.error_mm is not None]
        return {"objects": len(objects), "miou": round(float(np.mean([o.iou for o in objects])), 4),
                "found": round(float(np.mean([o.error_mm is not None for o in objects])), 4),
                "centroid_error_mm": round(float(np.mean(errors)), 2) if errors else None,
                "success": round(float(np.mean([o.success for o in objects])), 4)}

    kinds = sorted({o.kind for o in result.objects})
    per_kind = {k: block([o for o in result.objects if o.kind == k]) for k in kinds}
    overall = block(result.objects)
    errors = [o.error_mm for o in result.objects if o.error_mm is not None]
    offsets = [o.centre_xy_mm for o in result.objects if o.centre_xy_mm is not None]
    top_offsets = [o.top_xy_mm for o in result.objects if o.top_xy_mm is not None]
    place_offsets = [o.place_xy_mm for o in result.objects if o.place_xy_mm is not None]
    ms = statistics.median(result.frame_ms) if result.frame_ms else None
    min_success = min(v["success"] for v in per_kind.values()) if per_kind else 0.0
    return {"backend": result.backend, "model_id": result.model_id, "scenes": result.config.scenes,
            "seed": result.config.seed, **overall,
            "centroid_error_median_mm": round(float(np.median(errors)), 2) if errors else None,
            "centroid_error_p90_mm": round(float(np.percentile(errors, 90)), 2) if errors else None,
            "centre_xy_offset_mm": round(float(np.mean(offsets)), 2) if offsets else None,
            "top_xy_offset_mm": round(float(np.mean(top_offsets)), 2) if top_offsets else None,
            "place_xy_offset_mm": round(float(np.mean(place_offsets)), 2) if place_offsets else None,
            "place_xy_offset_max_mm": round(float(np.max(place_offsets)), 2) if place_offsets else None,
            "false_positives_per_scene": round(result.false_positives / max(result.config.scenes, 1), 3),
            "ms_per_frame": round(ms, 1) if ms is not None else None, "min_success_per_kind": min_success,
            "per_kind": per_kind,
            "meets": {"miou": overall["miou"] >= TARGETS["miou"],
                      "centroid_error_mm": overall["centroid_error_mm"] is not None
                      and overall["centroid_error_mm"] <= TARGETS["centroid_error_mm"],
                      "success_per_kind": min_success >= TARGETS["success_per_kind"],
                      "ms_per_frame": None if ms is None else ms <= TARGETS["ms_per_frame"]}}  # untimed rows: None


def _cell(value: object) -> str:
    return "-" if value is None else str(value)


def rows(summaries: list[dict]) -> list[tuple[str, ...]]:
    out: list[tuple[str, ...]] = [("backend", "kind", "objects", "mIoU", "found", "centroid err mm", "success")]
    for s in summaries:
        for kind, k in s["per_kind"].items():
            out.append((s["backend"], kind, str(k["objects"]), _cell(k["miou"]), _cell(k["found"]),
                        _cell(k["centroid_error_mm"]), _cell(k["success"])))
        out.append((s["backend"], "ALL", str(s["objects"]), _cell(s["miou"]), _cell(s["found"]),
                    _cell(s["centroid_error_mm"]), _cell(s["success"])))
    return out


def report(results: list[EvalResult], write: bool = True, update_model_card: bool = False) -> dict:
    """Print the table and (last line) one JSON object; optionally write docs/results and the model card."""
    import json

    summaries = [summary(r) for r in results]
    table = rows(summaries)
    print(reports.format_table(table))
    lines = [f"{s['backend']}: {s['ms_per_frame']} ms/frame, centroid error median {s['centroid_error_median_mm']}"
             f" mm, p90 {s['centroid_error_p90_mm']} mm, false positives/scene {s['false_positives_per_scene']};"
             f" from the body centre: centroid {s['centre_xy_offset_mm']}, top {s['top_xy_offset_mm']}, place"
             f" {s['place_xy_offset_mm']} (max {s['place_xy_offset_max_mm']}) mm" for s in summaries]
    print("\n".join(lines))
    figures = {"targets": TARGETS, "results": summaries}
    if write:
        notes = "\n".join(f"- {line}" for line in lines) + "\n\n" + NOTES.format(seed=results[0].config.seed)
        reports.save("segmentation", table, figures, notes=notes)
    if update_model_card:
        for r, s in zip(results, summaries, strict=True):
            if r.backend == "dense":
                folder = r.config.model_dir or MODELS_DIR / r.model_id
                update_card(folder, heldout=s)
    print(json.dumps(figures))
    return figures


NOTES = ("Held-out generated scenes (seed {seed}, disjoint from the training renders' seed 0), 1–6 objects each. "
         "Truth centroid: median of the object's visible surface points (exact mask, noise-free depth); "
         "found: a detection of the right kind with IoU ≥ 0.5; success: found and centroid within 5 mm. "
         "mIoU counts missed objects as 0. ms/frame: backend + centroids on this CPU, median over scenes. "
         "oracle = the rig's exact masks: the upper bound the centroid method reaches with perfect masks. "
         "Rows backend/tactex: the same masks with the seed's centroid, the edge band's pixels dropped "
         "(unsuffixed rows: `band_filled`, the band's pixels kept with the nearest inner depth). "
         "From the body centre: horizontal distance of the centroid, the press point (top) and the answer's "
         "place (`Detection.place_base`) from the object's origin, mean over found objects.")

"""Where the product aims a press, against where the object's top is, on held-out generated scenes.

    python -m benchmarks.press_aim [--scenes 15] [--backends oracle,dense]

The orchestrator presses at `Detection.top_base` (`services.segmentation.centroid.top`, from camera depth).
Per kind, this prints its horizontal distance from the noise-free highest band (`sim_rig.press.highest_band_of`,
what `top` estimates) and from `sim_rig.press.top_of` (the top above the centre of mass, where fruit-ripeness
presses aim), plus how far those two lie apart. Overall it prints the bias and sd of the product's error per
base axis: the error `hardness-arm` presses are aimed with (generator 1.6). Last line: one JSON object;
docs/results/press_aim.md and .json.
"""

from __future__ import annotations

import argparse
import json
import os
from collections import defaultdict
from dataclasses import dataclass

os.environ.setdefault("MUJOCO_GL", "egl")  # before anything imports mujoco

import numpy as np  # noqa: E402

from services.core import reports  # noqa: E402
from services.segmentation.backends import BackendContext, make_backend  # noqa: E402
from services.segmentation.dataset import SETTLE_S, scene_for  # noqa: E402
from services.segmentation.detector import detect  # noqa: E402
from services.segmentation.evaluation import MATCH_IOU, best_match, capture  # noqa: E402
from services.segmentation.settings import SegmentationSettings  # noqa: E402
from sim_rig.objects.catalogue import PRODUCE  # noqa: E402
from sim_rig.press import highest_band_of, top_of  # noqa: E402
from sim_rig.segmentation import TruthMasks  # noqa: E402
from sim_rig.world import World  # noqa: E402

HELD_OUT_SEED = 9  # the segmentation benchmark's held-out scenes
DEPTH_FRAMES = 10


@dataclass
class Aim:
    kind: str
    error_xy_mm: np.ndarray  # product's press point − noise-free highest band, base x, y
    from_com_top_mm: float  # product's press point to top_of
    band_from_com_top_mm: float  # highest band to top_of, noise-free


def aims_in_scene(index: int, backends: dict, current: dict) -> dict[str, list[Aim]]:
    world = World(scene_for(HELD_OUT_SEED, index))
    masks = TruthMasks(world)
    try:
        world.settle(SETTLE_S)
        frame = capture(world, masks, DEPTH_FRAMES)
        current["truth"] = (frame.instances, frame.kinds)
        names = [o.name for o in world.scene.objects]
        band = {n: highest_band_of(world, n) for n in names}
        com_top = {n: top_of(world, n) for n in names}
        out: dict[str, list[Aim]] = {}
        for backend_name, backend in backends.items():
            found = detect(backend, frame.rgb, frame.depth, sorted(PRODUCE), frame.camera, frame.base_T_camera)
            out[backend_name] = []
            for k, kind in enumerate(frame.kinds):
                iou, j = best_match(found, frame.instances == k + 1, kind)
                if iou < MATCH_IOU or found[j].top_base is None:
                    continue
                p, name = found[j].top_base, names[k]
                at = np.array([p.x, p.y])
                out[backend_name].append(Aim(kind, (at - band[name][:2]) * 1000,
                                             float(np.linalg.norm(at - com_top[name][:2]) * 1000),
                                             float(np.linalg.norm(band[name][:2] - com_top[name][:2]) * 1000)))
        return out
    finally:
        masks.close()
        world.close()


def _mm(values: list[float]) -> str:
    return f"{np.mean(values):.1f} (max {np.max(values):.1f})"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scenes", type=int, default=15)
    parser.add_argument("--backends", default="oracle,dense")
    args = parser.parse_args()
    current: dict = {}
    names = args.backends.split(",")
    backends = {n: make_backend(n, BackendContext(SegmentationSettings(backend=n, threads=1),
                                                  truth=lambda: current["truth"])) for n in names}
    aims: dict[str, list[Aim]] = defaultdict(list)
    try:
        for index in range(args.scenes):
            for name, found in aims_in_scene(index, backends, current).items():
                aims[name] += found
    finally:
        for backend in backends.values():
            backend.close()
    rows: list[tuple[str, ...]] = [("backend", "kind", "objects", "to highest band mm", "to top_of mm",
                                    "band to top_of mm")]
    figures: dict = {"scenes": args.scenes, "seed": HELD_OUT_SEED, "backends": {}}
    for name in names:
        by_kind: dict[str, list[Aim]] = defaultdict(list)
        for aim in aims[name]:
            by_kind[aim.kind].append(aim)
        for kind, group in sorted(by_kind.items()) + [("ALL", aims[name])]:
            rows.append((name, kind, str(len(group)), _mm([float(np.linalg.norm(a.error_xy_mm)) for a in group]),
                         _mm([a.from_com_top_mm for a in group]), _mm([a.band_from_com_top_mm for a in group])))
        errors = np.array([a.error_xy_mm for a in aims[name]])
        figures["backends"][name] = {
            "objects": len(errors),
            "to_highest_band_mm": round(float(np.linalg.norm(errors, axis=1).mean()), 2),
            "to_top_of_mm": round(float(np.mean([a.from_com_top_mm for a in aims[name]])), 2),
            "bias_xy_mm": [round(float(v), 2) for v in errors.mean(axis=0)],
            "sd_xy_mm": [round(float(v), 2) for v in errors.std(axis=0)],
            "band_to_top_of_mm": {k: round(float(np.mean([a.band_from_com_top_mm for a in g])), 1)
                                  for k, g in sorted(by_kind.items())},
        }
    print(reports.format_table(rows))
    notes = (f"{args.scenes} held-out generated scenes (seed {HELD_OUT_SEED}, as `benchmarks.segmentation`), exact "
             "extrinsics. to highest band: the product's press point (`Detection.top_base`) to the noise-free "
             "highest band (`sim_rig.press.highest_band_of`); to top_of: to the top above the centre of mass; "
             "band to top_of: how far those two lie apart. mean (max), horizontal. JSON: the error's bias and "
             "sd per base axis.")
    reports.save("press_aim", rows, figures, notes)
    print(json.dumps(figures))


if __name__ == "__main__":
    main()

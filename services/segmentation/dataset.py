"""Rig-render segmentation datasets: generated scenes of 1–6 objects with exact per-pixel labels.

One `.npz` per scene (RGB, depth, class map, instance map, the resolved scene as JSON) plus `card.json`
(what was rendered, from which seeds, by which command). Scene seeds are `seed · 1 000 000 + i`, so
datasets with different seeds never share a scene — the benchmark's held-out scenes use their own seed.
Depth is what the service segments with: the per-pixel median of `depth_frames` noisy frames. Renders made
before depth was stored (before 2026-12-17) read back with `depth = None` and train RGB models only.
"""

from __future__ import annotations

import json
import time
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from services.segmentation.labels import PRODUCE_CLASSES
from services.segmentation.settings import SegmentationSettings
from services.sensors.depth import median_depth
from sim_rig.scene import Scene, generate
from sim_rig.segmentation import TruthMasks
from sim_rig.world import World

SETTLE_S = 0.2  # objects start 0.1 mm above the table; let them come to rest as in the running rig
SEED_STRIDE = 1_000_000
DEPTH_FRAMES: int = SegmentationSettings.model_fields["depth_frames"].default  # as the service filters depth


@dataclass(frozen=True)
class Sample:
    rgb: np.ndarray  # H×W×3 uint8
    classes: np.ndarray  # H×W uint8, index into PRODUCE_CLASSES
    instances: np.ndarray  # H×W int16, 0 = background, k + 1 = scene.objects[k]
    scene: Scene
    depth: np.ndarray | None = None  # H×W float32 metres, median of DEPTH_FRAMES noisy frames (0 = no reading)


def scene_for(seed: int, index: int, max_objects: int = 6) -> Scene:
    """The `index`-th generated scene of a dataset seeded `seed` (1…max_objects objects)."""
    scene_seed = seed * SEED_STRIDE + index
    n_objects = int(np.random.default_rng(scene_seed).integers(1, max_objects + 1))
    return generate(scene_seed, n_objects)


def class_map(instances: np.ndarray, kinds: list[str]) -> np.ndarray:
    """Instance map → class map (uint8 class ids of PRODUCE_CLASSES)."""
    lookup = np.array([0, *(PRODUCE_CLASSES.index(k) for k in kinds)], np.uint8)
    return lookup[instances]


def render_sample(scene: Scene) -> Sample:
    world = World(scene)
    masks = TruthMasks(world)
    try:
        world.settle(SETTLE_S)
        rgb, _ = world.render_rgbd(noise=False)
        depth = median_depth(world.still_depth_frames(DEPTH_FRAMES))
        instances = masks.instance_map()
    finally:
        masks.close()
        world.close()
    return Sample(rgb, class_map(instances, [o.kind for o in world.scene.objects]), instances, world.scene, depth)


def write_sample(path: Path, sample: Sample) -> None:
    extra = {} if sample.depth is None else {"depth": sample.depth.astype(np.float32)}
    np.savez_compressed(path, rgb=sample.rgb, classes=sample.classes, instances=sample.instances,
                        scene=np.array(sample.scene.model_dump_json()), **extra)


def read_sample(path: Path) -> Sample:
    with np.load(path) as data:
        return Sample(data["rgb"], data["classes"], data["instances"],
                      Scene.model_validate_json(str(data["scene"])), data.get("depth"))


def sample_paths(folder: Path) -> list[Path]:
    return sorted(folder.glob("scene_*.npz"))


def _render_one(job: tuple[Path, int, int, int]) -> None:
    out, seed, index, max_objects = job
    path = out / f"scene_{index:05d}.npz"
    if not path.exists():  # resumable
        tmp = path.with_suffix(".tmp.npz")
        write_sample(tmp, render_sample(scene_for(seed, index, max_objects)))
        tmp.rename(path)


def generate_dataset(out: Path, n_scenes: int, seed: int = 0, max_objects: int = 6, workers: int = 1,
                     command: str = "") -> dict:
    """Render `n_scenes` scenes into `out` (scenes already there are kept) and write its card."""
    out.mkdir(parents=True, exist_ok=True)
    start = time.monotonic()
    jobs = [(out, seed, i, max_objects) for i in range(n_scenes)]
    if workers == 1:
        for job in jobs:
            _render_one(job)
    else:
        with ProcessPoolExecutor(workers) as pool:
            list(pool.map(_render_one, jobs, chunksize=4))
    kinds: dict[str, int] = {}
    for index in range(n_scenes):
        for obj in scene_for(seed, index, max_objects).objects:
            kinds[obj.kind] = kinds.get(obj.kind, 0) + 1
    card = {"kind": "segmentation-rig-renders", "scenes": n_scenes, "seed": seed, "max_objects": max_objects,
            "scene_seeds": f"{seed} * {SEED_STRIDE} + [0, {n_scenes})", "classes": list(PRODUCE_CLASSES),
            "objects_per_kind": dict(sorted(kinds.items())), "depth_frames": DEPTH_FRAMES,
            "seconds": round(time.monotonic() - start, 1), "command": command}
    (out / "card.json").write_text(json.dumps(card, indent=2) + "\n")
    return card


def iter_samples(folder: Path) -> Iterator[Sample]:
    for path in sample_paths(folder):
        yield read_sample(path)

"""Scene files and the seeded generator."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from sim_rig.objects.catalogue import PRODUCE
from sim_rig.scene import Scene, SceneObject, Workspace, generate

SCENES = Path(__file__).resolve().parents[2] / "sim_rig" / "scenes"


def test_generation_is_deterministic_per_seed() -> None:
    assert generate(7, 6) == generate(7, 6)
    assert generate(7, 6) != generate(8, 6)


@pytest.mark.parametrize("seed", range(10))
def test_generated_objects_do_not_overlap_and_are_reachable(seed: int) -> None:
    scene = generate(seed, 6, reference_fraction=0.2)
    assert len(scene.objects) == 6
    for i, a in enumerate(scene.objects):
        assert scene.workspace.contains(a.x, a.y)
        for b in scene.objects[i + 1:]:
            gap = math.hypot(a.x - b.x, a.y - b.y) - a.footprint_radius_m() - b.footprint_radius_m()
            assert gap > 0.01, (a.name, b.name)


def test_resolved_values_respect_the_ripeness_bands() -> None:
    scene = generate(3, 6)
    for obj in scene.objects:
        lo, hi = PRODUCE[obj.kind].stage(obj.ripeness).shore00
        assert lo <= obj.shore00 <= hi
    assert scene.resolve() == scene  # idempotent


@pytest.mark.parametrize("suffix", [".yaml", ".json"])
def test_scene_files_round_trip(tmp_path: Path, suffix: str) -> None:
    scene = generate(11, 4)
    path = tmp_path / f"scene{suffix}"
    scene.save(path)
    assert Scene.load(path) == scene


def test_bad_scene_objects_are_refused() -> None:
    with pytest.raises(ValueError, match="unknown produce kind"):
        SceneObject(kind="durian", x=0, y=-0.4)
    with pytest.raises(ValueError, match="no ripeness stage"):
        SceneObject(kind="banana", ripeness="rotten", x=0, y=-0.4)
    with pytest.raises(ValueError, match="spans Shore 00"):
        SceneObject(kind="banana", ripeness="ripe", shore00=95, x=0, y=-0.4)
    with pytest.raises(ValueError, match="explicit shore00"):
        SceneObject(kind="cube", x=0, y=-0.4)


def test_too_many_objects_fail_clearly() -> None:
    with pytest.raises(ValueError, match="could not place"):
        generate(0, 40, workspace=Workspace(x=(-0.1, 0.0), y=(-0.4, -0.3)), max_tries=300)


@pytest.mark.parametrize("path", sorted(SCENES.glob("*.yaml")), ids=lambda p: p.stem)
def test_shipped_scene_files_load(path: Path) -> None:
    scene = Scene.load(path).resolve()
    assert scene.objects and all(scene.workspace.contains(o.x, o.y) for o in scene.objects)

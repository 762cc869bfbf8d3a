"""Ray-cast gap maps in front of the tactile pad."""

from __future__ import annotations

import numpy as np
import pytest

from sim_rig.scene import Scene, SceneObject
from sim_rig.touch import GapSensor
from sim_rig.world import World

DOWN = np.diag([1.0, -1.0, -1.0])  # pad frame whose +z (press direction) points down


@pytest.fixture(scope="module")
def sphere_world() -> World:
    world = World(Scene(objects=[SceneObject(kind="sphere", shore00=50, length_mm=40, x=0.0, y=-0.45)]))
    world.settle(0.5)
    return world


def test_gap_follows_the_pad_height(sphere_world: World) -> None:
    sensor = GapSensor(sphere_world.model)
    top = np.array(sphere_world.truth()[0].position) + [0, 0, 0.020]
    for lift_mm in (3.0, 0.5, -1.0):
        gap = sensor.gap_mm(sphere_world.data, top + [0, 0, lift_mm / 1000], DOWN)
        assert gap.min() == pytest.approx(lift_mm, abs=0.01)
        assert gap[60, 80] == pytest.approx(lift_mm, abs=0.01)  # the centre ray hits the apex


def test_gap_is_curved_like_the_sphere(sphere_world: World) -> None:
    sensor = GapSensor(sphere_world.model, shape=(120, 160))
    top = np.array(sphere_world.truth()[0].position) + [0, 0, 0.020]
    gap = sensor.gap_mm(sphere_world.data, top, DOWN)
    # 9 mm off-centre on a 20 mm sphere: the surface falls away by R − √(R² − x²) ≈ 2.14 mm.
    col = int(round((9.0 + 9.3) / 18.6 * 160 - 0.5))
    assert gap[60, col] == pytest.approx(20 - np.sqrt(20**2 - 9.0**2), abs=0.1)


def test_nothing_in_range_is_infinite(sphere_world: World) -> None:
    sensor = GapSensor(sphere_world.model)
    far = np.array([0.3, 0.3, 0.3])
    assert np.isinf(sensor.gap_mm(sphere_world.data, far, DOWN)).all()


class AlwaysCasting(GapSensor):
    def in_reach(self, data, start, axis) -> bool:  # noqa: ANN001 - the reference: every call casts
        return True


def test_the_reach_test_never_changes_a_gap_map(sphere_world: World) -> None:
    """Poses from touching to well clear of the sphere and the table, tilted: skipping the cast where
    nothing is in reach gives the map the full cast gives, and skips it in free air."""
    fast, full = GapSensor(sphere_world.model), AlwaysCasting(sphere_world.model)
    top = np.array(sphere_world.truth()[0].position) + [0, 0, 0.020]
    rng = np.random.default_rng(0)
    skipped = 0
    for _ in range(200):
        origin = top + rng.uniform([-0.05, -0.05, -0.002], [0.05, 0.05, 0.08])
        tilt = rng.uniform(-0.4, 0.4, size=2)
        cx, sx, cy, sy = np.cos(tilt[0]), np.sin(tilt[0]), np.cos(tilt[1]), np.sin(tilt[1])
        rotation = DOWN @ np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]]) @ np.array([[cy, 0, sy], [0, 1, 0],
                                                                                     [-sy, 0, cy]])
        start = origin - rotation[:, 2] * 0.5
        skipped += not fast.in_reach(sphere_world.data, start, rotation[:, 2])
        np.testing.assert_array_equal(fast.gap_mm(sphere_world.data, origin, rotation),
                                      full.gap_mm(sphere_world.data, origin, rotation))
        assert fast.geom_at_min() == full.geom_at_min()
    assert 20 < skipped < 180  # both branches ran

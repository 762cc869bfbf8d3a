"""The arm in generated scenes: it reaches above every object within 1 mm, and presses tell hardness."""

from __future__ import annotations

import numpy as np
import pytest

from services.tactile.metrics import detect_markers, marker_displacement, ssim_volume
from sim_rig.control.cartesian import tool_down
from sim_rig.press import highest_band_of, press, top_of
from sim_rig.scene import Scene, SceneObject, generate
from sim_rig.world import World


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_the_arm_reaches_every_object_of_a_generated_scene(seed: int) -> None:
    world = World(generate(seed, 5))
    world.settle(0.3)
    controller = world.arm.controller
    for obj in world.scene.objects:
        target = top_of(world, obj.name) + [0, 0, 0.01]  # hovering 10 mm above its top
        controller.move_to(tool_down(target))
        while not controller.done:
            world.step(0.02)
        reached = controller.site_pose().translation()
        assert controller.error is None, obj.name
        assert np.linalg.norm(reached - target) < 0.001, obj.name


def test_a_soft_and_a_hard_object_of_one_shape_press_differently() -> None:
    def last_frame(shore00: float) -> tuple[float, float]:
        world = World(Scene(objects=[SceneObject(kind="sphere", shore00=shore00, length_mm=40, x=-0.1, y=-0.45)]))
        world.settle(0.3)
        world.arm.controller.move_to(tool_down(top_of(world, "sphere_0") + [0, 0, 0.02]))
        while not world.arm.controller.done:
            world.step(0.02)
        reference = world.tactile.frame().image
        world.arm.controller.move_to(tool_down(top_of(world, "sphere_0") - [0, 0, 0.003]))
        while not world.arm.controller.done:
            world.step(0.02)
        image = world.tactile.frame().image
        return ssim_volume(reference, image), marker_displacement(detect_markers(reference), detect_markers(image))

    soft_ssim, soft_px = last_frame(30)
    hard_ssim, hard_px = last_frame(90)
    # Same 3 mm press: the hard sphere imprints the gel far more (it takes the gel's share).
    assert hard_ssim < soft_ssim - 0.01
    assert hard_px > soft_px + 1.0


def test_press_needs_the_gelsight_arm() -> None:
    world = World(Scene(arm=None, objects=[SceneObject(kind="lime", x=-0.1, y=-0.45)]))
    with pytest.raises(ValueError, match="GelSight arm"):
        press(world, "lime_0")


def test_top_of_an_orange_is_its_top_not_the_table() -> None:
    """A ray straight down the axis of a revolved mesh passes its pole vertex and could miss the fruit."""
    orange = SceneObject(kind="orange", ripeness="fresh", shore00=77.3, length_mm=73.3, width_mm=73.8, x=-0.1363,
                         y=-0.6234, yaw_deg=11.1, colour_seed=1681637875)
    world = World(Scene(seed=2118643072, objects=[orange]))
    world.settle(0.3)
    top = top_of(world, "orange_0")
    centre = world.data.xipos[world.model.body("orange_0").id]
    assert abs(top[2] - (centre[2] + 0.0369)) < 0.004  # about half its 73.8 mm width above its centre


@pytest.mark.parametrize("kind", ["pear", "strawberry"])
def test_a_press_does_not_tip_the_fruit_over(kind: str) -> None:
    """A pear stands on a flattened base, a strawberry lies on its side: before, both tipped over under the
    pad and TactEx's contact rule never fired (24 and 23 of 25 hardness-arm presses)."""
    world = World(Scene(seed=2, objects=[SceneObject(kind=kind, ripeness="ripe" if kind == "pear" else "fresh",
                                                     x=-0.10, y=-0.45, yaw_deg=30)]))
    world.settle(0.5)
    body = world.model.body(f"{kind}_0").id
    before = world.data.xquat[body].copy()
    got = press(world, f"{kind}_0")
    tilt_deg = np.degrees(2 * np.arccos(min(1.0, abs(float(np.dot(before, world.data.xquat[body]))))))
    reference, first = got.reference, got.frames[0]
    assert got.depths_mm[0] < 8  # the rule fired well before the search's 12 mm end
    assert marker_displacement(detect_markers(reference), detect_markers(first)) >= 2.0
    assert tilt_deg < 20, tilt_deg


@pytest.mark.parametrize("yaw_deg", [30, 120])
def test_a_lying_strawberry_stays_under_the_pad(yaw_deg: float) -> None:
    """press() steps on as the arm service does (a step is over once the joints rest): held through the
    controller's 1.5 s settle timeout at every step, lying strawberries rolled 10-25 mm away and the later
    frames lost the contact, which the product's presses never saw."""
    world = World(Scene(seed=3, objects=[SceneObject(kind="strawberry", ripeness="overripe", x=-0.05, y=-0.50,
                                                     yaw_deg=yaw_deg)]))
    world.settle(1.0)
    body = world.model.body("strawberry_0").id
    before = world.data.xipos[body].copy()
    got = press(world, "strawberry_0")
    moved_mm = float(np.linalg.norm(world.data.xipos[body][:2] - before[:2])) * 1000
    ssim = [ssim_volume(got.reference, frame) for frame in got.frames]
    assert moved_mm < 5, moved_mm
    assert ssim[-1] < ssim[0]  # deeper is more contact, not less




def test_a_press_goes_where_it_is_aimed() -> None:
    """hardness-arm presses aim off the top by a camera's error (generator 1.6): the pad presses, and rises
    back, at the point it was given in the table plane."""
    world = World(Scene(seed=4, objects=[SceneObject(kind="sphere", shore00=60, x=-0.10, y=-0.45)]))
    world.settle(0.3)
    at = top_of(world, "sphere_0") + [0.003, -0.002, 0.0]
    got = press(world, "sphere_0", at=at)
    assert world.arm is not None and got.contact is not None
    pad = world.arm.controller.site_pose(measured=True).translation()
    assert np.allclose(pad[:2], at[:2], atol=5e-4), (pad[:2] - at[:2]) * 1000


@pytest.mark.parametrize(("kind", "ripeness", "off_mm"), [("lime", "ripe", (0, 1.5)), ("mango", "ripe", (5, 15))])
def test_the_highest_band_is_where_the_product_aims(kind: str, ripeness: str, off_mm: tuple[float, float]) -> None:
    """A round fruit's highest band is its top above the centre of mass; a lying mango's is several mm off it,
    where segmentation.centroid.top sends the arm."""
    world = World(Scene(seed=5, objects=[SceneObject(kind=kind, ripeness=ripeness, x=-0.10, y=-0.45, yaw_deg=40)]))
    world.settle(0.5)
    band, top = highest_band_of(world, f"{kind}_0"), top_of(world, f"{kind}_0")
    apart_mm = float(np.hypot(*(band[:2] - top[:2]))) * 1000
    assert off_mm[0] <= apart_mm <= off_mm[1], apart_mm
    assert band[2] >= top[2] - 1e-4  # nothing of the fruit is higher than its highest band

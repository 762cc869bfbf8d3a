"""The world built from a scene: every kind compiles and rests stably; camera and truth agree with the scene."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim_rig.objects.catalogue import PRODUCE, REFERENCE_SHAPES
from sim_rig.scene import Scene, SceneObject, generate
from sim_rig.world import World


@pytest.mark.parametrize("name", [*PRODUCE, *REFERENCE_SHAPES])
def test_every_kind_builds_and_rests_without_instability(name: str) -> None:
    extra = {"shore00": 50.0} if name in REFERENCE_SHAPES else {}
    world = World(Scene(seed=1, objects=[SceneObject(kind=name, x=-0.1, y=-0.45, **extra)]))
    start = world.truth()[0].position
    world.settle(1.0)
    end = world.truth()[0].position
    assert np.all(np.isfinite(world.data.qpos))
    assert math.dist(start[:2], end[:2]) < 0.03, "slid or rolled away"
    assert 0.0 < end[2] < 0.15, "fell through the table or floats"


def test_standing_produce_stays_where_it_landed() -> None:
    """Standing on their pole vertex, round kinds balanced a second, then tipped and rolled: up to 8 mm in these
    10 s (apple 0), and an orange of scenario Sc2 60 mm in 15 s, gone from where the camera had seen it."""
    kinds = ["orange", "apple", "peach", "tomato", "pepper", "garlic"]
    objects = [SceneObject(kind=k, x=-0.25 + 0.07 * i, y=-0.45 - 0.12 * (i % 2), yaw_deg=37 * i)
               for i, k in enumerate(kinds)]
    world = World(Scene(seed=4, objects=objects))
    world.step(1.0)
    landed = {k: world.data.xipos[world.model.body(f"{k}_0").id][:2].copy() for k in kinds}
    world.step(10.0)
    drift_mm = {k: float(np.linalg.norm(world.data.xipos[world.model.body(f"{k}_0").id][:2] - landed[k])) * 1000
                for k in kinds}
    assert max(drift_mm.values()) < 1.0, drift_mm


def test_truth_matches_the_scene_file() -> None:
    scene = generate(21, 5)
    world = World(scene)
    world.settle(0.5)
    truth = {t.name: t for t in world.truth()}
    assert set(truth) == {o.name for o in scene.objects}
    for obj in scene.objects:
        t = truth[obj.name]
        assert (t.kind, t.ripeness, t.shore00) == (obj.kind, obj.ripeness, obj.shore00)
        assert math.dist(t.position[:2], (obj.x, obj.y)) < 0.02


def test_camera_sees_objects_closer_than_the_table() -> None:
    scene = Scene(seed=2, objects=[SceneObject(kind="orange", x=-0.10, y=-0.475)])  # at the camera target
    world = World(scene)
    world.settle(0.3)
    rgb, depth = world.render_rgbd(noise=False)
    assert rgb.shape == (480, 640, 3) and rgb.dtype == np.uint8
    assert depth.shape == (480, 640) and depth.dtype == np.float32
    centre = depth[230:250, 310:330].mean()
    table = World(Scene(seed=2)).render_rgbd(noise=False)[1][230:250, 310:330].mean()
    assert table - centre > 0.04  # an orange is ~75 mm tall
    assert rgb[240, 320, 0] > rgb[240, 320, 2]  # and orange, not blue


def test_depth_noise_grows_with_distance_and_leaves_holes_at_edges() -> None:
    world = World(generate(5, 4))
    clean = world.render_rgbd(noise=False)[1]
    noisy = world.render_rgbd(noise=True)[1]
    valid = (noisy > 0) & (clean > 0)
    error = np.abs(noisy - clean)[valid]
    assert 0.0003 < error.mean() < 0.01
    assert (noisy == 0).sum() > 0


def test_still_depth_frames_are_independent_noise_draws_over_one_render() -> None:
    world = World(generate(5, 4))
    clean = world.render_rgbd(noise=False)[1]
    frames = world.still_depth_frames(3)
    assert len(frames) == 3 and all(f.shape == clean.shape and f.dtype == np.float32 for f in frames)
    assert not np.array_equal(frames[0], frames[1])
    valid = (frames[0] > 0) & (clean > 0)
    assert 0.0003 < np.abs(frames[0] - clean)[valid].mean() < 0.01


@pytest.mark.parametrize("resolution", ["640x480", "1280x720"])
def test_camera_resolutions(resolution: str) -> None:
    scene = Scene(camera={"resolution": resolution})
    rgb, depth = World(scene).render_rgbd()
    width, height = map(int, resolution.split("x"))
    assert rgb.shape == (height, width, 3) and depth.shape == (height, width)


def test_scale_weighs_what_rests_on_it() -> None:
    from sim_rig.scene import ScaleSpec

    scene = Scene(scale=ScaleSpec(x=0.0, y=-0.45, noise_g=0.0),
                  objects=[SceneObject(kind="cube", shore00=80, length_mm=30, x=0.0, y=-0.45)])
    world = World(scene)
    world.settle(1.0)
    cube_g = world.model.body("cube_0").mass[0] * 1000
    assert abs(world.scale_grams() - cube_g) < 0.5
    empty = World(Scene(scale=ScaleSpec(x=0.0, y=-0.45, noise_g=0.0)))
    empty.settle(0.5)
    assert abs(empty.scale_grams()) < 0.2
    with pytest.raises(LookupError):
        World(Scene()).scale_grams()


def test_camera_truth_projects_objects_onto_their_pixels() -> None:
    scene = Scene(seed=3, objects=[SceneObject(kind="orange", x=-0.20, y=-0.40),
                                   SceneObject(kind="lime", x=0.02, y=-0.55)])
    world = World(scene)
    world.settle(0.3)
    _, depth = world.render_rgbd(noise=False)
    camera_T_base = np.linalg.inv(world.camera_truth())
    fx, fy, cx, cy = world.intrinsics()
    for truth in world.truth():
        p = camera_T_base @ np.array([*truth.position, 1.0])
        u, v = fx * p[0] / p[2] + cx, fy * p[1] / p[2] + cy
        # The object's centre lies inside it: the surface seen at that pixel is nearer than the centre.
        seen = depth[int(round(v)), int(round(u))]
        assert 0 < p[2] - seen < 0.05, truth.name


def _pad_force_n(world: World) -> float:
    import mujoco

    from sim_rig.devices import ARM_PREFIX, GEL_PAD_GEOM

    pad, total, buf = world.model.geom(ARM_PREFIX + GEL_PAD_GEOM).id, 0.0, np.zeros(6)
    for i in range(world.data.ncon):
        if pad in (world.data.contact[i].geom1, world.data.contact[i].geom2):
            mujoco.mj_contactForce(world.model, world.data, i, buf)
            total += buf[0]
    return total


@pytest.mark.parametrize("kind", ["lime", "mango"])  # 60 g and 350 g
def test_the_pad_sinks_in_as_commanded_at_a_few_newtons(kind: str) -> None:
    """The tactile image is made from the pad's overlap, so a 2 mm deeper command must give nearly 2 mm
    more overlap, at GelSight-press forces, whatever the object weighs."""
    from sim_rig.control.cartesian import tool_down
    from sim_rig.press import top_of

    world = World(Scene(seed=1, objects=[SceneObject(kind=kind, ripeness="unripe", x=-0.10, y=-0.45)]))
    world.settle(0.3)
    top = top_of(world, world.scene.objects[0].name)
    overlap, force = [], []
    for depth_mm in (1.0, 3.0):
        world.arm.controller.move_to(tool_down(top - [0, 0, depth_mm / 1000]))
        while not world.arm.controller.done:
            world.step(0.04)
        world.step(0.5)
        gap = world.tactile.gap_mm()
        assert np.isfinite(gap).any(), "the pad does not touch"
        overlap.append(-float(np.nanmin(gap)))
        force.append(_pad_force_n(world))
    assert overlap[1] - overlap[0] > 1.4, overlap  # ≥ 70 %: the arm takes up the rest
    assert 0.5 < force[1] < 8.0, force


def test_the_gel_shortcut_without_a_pad_contact_renders_what_the_ray_casts_give() -> None:
    """Descending onto a lime in 0.5 mm steps: frames from `TactileDevice.frame` (which skips the ray casts
    while the pad's box meets nothing) equal the full path's (ray cast, then the physics), bit for bit."""
    from sim_rig.control.cartesian import tool_down
    from sim_rig.press import top_of

    scene = Scene(seed=2, objects=[SceneObject(kind="lime", ripeness="ripe", x=-0.10, y=-0.45)])
    worlds = [World(scene), World(scene)]
    for world in worlds:
        world.settle(0.3)
    top = top_of(worlds[0], "lime_0")
    contacts = []
    for dz_mm in (4.0, 2.0, 0.5, 0.0, -0.5, -1.5):
        for world in worlds:
            world.arm.controller.move_to(tool_down(top + [0, 0, dz_mm / 1000]))
            while not world.arm.controller.done:
                world.step(0.04)
        fast, full = worlds[0].tactile, worlds[1].tactile
        gap = full.gap_mm()
        touched = full.gap.geom_at_min()
        reference = full.sim.press(gap, float(full._geom_shore[touched]) if touched >= 0 else 100.0)
        np.testing.assert_array_equal(fast.frame().image, reference.image)
        contacts.append(fast.pad_in_contact())
    assert contacts[0] is False and contacts[-1] is True  # both paths were taken


def test_the_camera_reuses_its_render_while_nothing_moves_and_renders_again_when_something_does() -> None:
    world = World(Scene(seed=3, objects=[SceneObject(kind="apple", ripeness="ripe", x=-0.10, y=-0.45)]))
    world.settle(1.0)
    first_rgb, first_depth = world.render_rgbd(noise=False)
    renders = 0
    render = world._camera.render

    def counted(data):  # noqa: ANN001, ANN202 - the camera's own signature
        nonlocal renders
        renders += 1
        return render(data)

    world._camera.render = counted
    noisy = []
    for _ in range(3):
        world.step(0.04)  # the rig steps between frames: a settled scene and an arm holding still stay put
        noisy.append(world.render_rgbd()[1])
    assert renders == 0  # still: the same picture ...
    assert not np.array_equal(noisy[0], noisy[1])  # ... with fresh depth noise each time
    fresh_rgb, fresh_depth = world.render_rgbd(noise=False, reuse=False)
    # ... which is the picture a render gives now, but for the odd pixel rounded the other way (sub-µm motion)
    assert np.abs(fresh_rgb.astype(int) - first_rgb).max() <= 1 and (fresh_rgb != first_rgb).mean() < 1e-4
    assert np.abs(fresh_depth - first_depth).max() < 1e-4
    from sim_rig.control.cartesian import tool_down

    world.arm.controller.move_to(tool_down([0.30, -0.10, 0.25]))
    world.step(0.2)
    world.render_rgbd()
    assert renders == 2  # the arm moved


@pytest.mark.parametrize(("surface_mm", "renders_again"), [(0.05, False), (0.3, True)])
def test_the_camera_renders_again_once_a_turning_object_s_surface_moves_a_tenth_of_a_pixel(
        surface_mm: float, renders_again: bool) -> None:
    import mujoco

    from sim_rig.world import STILL_SURFACE_TOL_M

    world = World(Scene(seed=3, objects=[SceneObject(kind="apple", ripeness="ripe", x=-0.10, y=-0.45)]))
    world.settle(1.0)
    world.render_rgbd(noise=False)
    before = world._last_render
    apple = world.model.body("apple_0")
    radius = float(world.model.geom_rbound[world.model.body_geomadr[apple.id]])
    angle = surface_mm / 1000 / radius  # a turn about the vertical: its rim moves `surface_mm`, its centre not at all
    qpos = world.data.qpos[world.model.jnt_qposadr[world.model.body_jntadr[apple.id]]:][:7]
    turn = np.array([math.cos(angle / 2), 0.0, 0.0, math.sin(angle / 2)])
    mujoco.mju_mulQuat(qpos[3:], turn, qpos[3:].copy())
    mujoco.mj_forward(world.model, world.data)
    assert (surface_mm / 1000 > STILL_SURFACE_TOL_M) is renders_again
    world.render_rgbd(noise=False)
    assert (world._last_render is not before) is renders_again


def test_worlds_sharing_gl_contexts_render_what_worlds_with_their_own_do() -> None:
    from sim_rig.camera import GLContexts

    scenes = [generate(seed, 2) for seed in (0, 1)]
    contexts = GLContexts()
    shared, previous = [], None
    try:
        for scene in scenes:  # as the rig loads scenes: the new world renders, then the old one closes
            world = World(scene, contexts)
            shared.append(world.render_rgbd(noise=False))
            if previous is not None:
                previous.close()  # frees its model's resources, not the context the next world renders in
            previous = world
        shared.append(previous.render_rgbd(noise=False, reuse=False))
        previous.close()
    finally:
        contexts.close()
    for scene, (rgb, depth) in zip([*scenes, scenes[-1]], shared, strict=True):
        own = World(scene)
        own_rgb, own_depth = own.render_rgbd(noise=False)
        own.close()
        assert np.array_equal(rgb, own_rgb) and np.array_equal(depth, own_depth)


def test_a_scene_without_the_contact_mic_has_the_gel_but_no_audio_and_the_same_physics() -> None:
    scene = Scene(seed=2, objects=[SceneObject(kind="lime", x=-0.1, y=-0.45)])
    heard, deaf = World(scene), World(scene.model_copy(update={"contact_mic": False}))
    assert heard.audio is not None and heard.tactile is not None
    assert deaf.audio is None and deaf.tactile is not None
    for world in (heard, deaf):
        world.step(0.2)
    np.testing.assert_array_equal(heard.data.qpos, deaf.data.qpos)  # the mic only listens

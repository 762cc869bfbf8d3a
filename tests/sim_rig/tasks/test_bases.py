"""The four packing bases: geometry (Fig. 3 of the MULSA supplementary) and material."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from sim_rig.tasks.packing import bases
from sim_rig.tasks.packing.task import PEG_RADIUS_M


def _compiled(geometry: bases.BaseGeometry) -> tuple[mujoco.MjModel, list[str]]:
    spec = mujoco.MjSpec()
    names = bases.add_base(spec.worldbody, geometry, (0.0, 0.0, 0.0))
    return spec.compile(), names


def _aabb(model: mujoco.MjModel, name: str) -> tuple[np.ndarray, np.ndarray]:
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    g = model.geom(name).id
    rot = data.geom_xmat[g].reshape(3, 3)
    half = np.abs(rot) @ model.geom_size[g]
    return data.geom_xpos[g] - half, data.geom_xpos[g] + half


@pytest.mark.parametrize("kind", ["hard_slanted", "soft_slanted"])
def test_slanted_bump_is_a_45_degree_slope_over_a_wall_leaving_2_mm(kind: str) -> None:
    model, names = _compiled(bases.BaseGeometry(kind))
    assert names == ["bump_face", "bump_slope"]
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    slope = model.geom("bump_slope").id
    normal = data.geom_xmat[slope].reshape(3, 3)[:, 2]
    assert math.degrees(math.acos(normal[2])) == pytest.approx(45.0, abs=1e-6)
    assert normal[0] < 0  # faces back into the pocket, towards the robot
    lo, _ = _aabb(model, "bump_face")
    back_wall_x = _aabb(model, "base_back")[1][0]
    gap = lo[0] - back_wall_x
    assert gap == pytest.approx(2 * PEG_RADIUS_M + 2e-3, abs=1e-9)
    # the slope's upper face runs from the top of the vertical face up to the front wall
    top_point = data.geom_xpos[slope] + normal * model.geom_size[slope][2]
    assert top_point[2] == pytest.approx(bases.SLOPE_FOOT_M + bases.BUMP_DEPTH_M / 2, abs=1e-9)


def test_soft_base_is_the_hard_geometry_padded_with_sponge() -> None:
    hard, _ = _compiled(bases.BaseGeometry("hard_slanted"))
    soft, _ = _compiled(bases.BaseGeometry("soft_slanted"))
    for name in ("bump_face", "bump_slope"):
        h, s = hard.geom(name), soft.geom(name)
        np.testing.assert_allclose(h.size, s.size)
        np.testing.assert_allclose(h.pos, s.pos)
        assert tuple(s.solref) == bases.SPONGE_SOLREF  # a spring
        assert tuple(h.solref) == bases.PLA_SOLREF
        assert s.priority[0] == 1  # the sponge's softness wins over the peg's stiff contact
    assert bases.BaseGeometry("soft_slanted").material == "sponge"
    assert bases.BaseGeometry("hard_slanted").material == "pla"
    for kind in ("back_flat", "left_flat"):
        assert bases.BaseGeometry(kind).material == "pla"


def test_sponge_gives_way_where_pla_does_not() -> None:
    """A 1 kg block resting on each material: it sinks millimetres into sponge, microns into PLA."""
    sink = {}
    for soft in (False, True):
        spec = mujoco.MjSpec()
        pad = {"solref": list(bases.SPONGE_SOLREF if soft else bases.PLA_SOLREF)}
        if soft:
            pad.update(solimp=list(bases.SPONGE_SOLIMP), priority=1)
        spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.05, 0.05, 0.01], **pad)
        body = spec.worldbody.add_body(pos=[0, 0, 0.03])
        body.add_freejoint()
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.01, 0.01, 0.01], mass=1.0, solref=[0.004, 1])
        model = spec.compile()
        data = mujoco.MjData(model)
        for _ in range(3000):
            mujoco.mj_step(model, data)
        sink[soft] = 0.02 - float(data.qpos[2])
    assert sink[False] < 2e-4
    assert 0.8e-3 < sink[True] < 8e-3
    assert sink[True] > 10 * sink[False]


@pytest.mark.parametrize("kind", ["back_flat", "left_flat"])
def test_flat_bump_position_varies_over_7_mm(kind: str) -> None:
    rng = np.random.default_rng(0)
    offsets = [bases.draw_geometry(kind, rng).offset_m for _ in range(200)]
    assert max(offsets) - min(offsets) > 6e-3
    assert max(abs(o) for o in offsets) <= bases.FLAT_RANGE_M / 2
    model, names = _compiled(bases.BaseGeometry(kind, 0.003))
    lo, hi = _aabb(model, "bump_flat")
    assert hi[2] == pytest.approx(bases.FLAT_TOP_M)
    along = 1 if kind == "back_flat" else 0
    assert (lo[along] + hi[along]) / 2 == pytest.approx(0.003)
    reach = hi[0] if kind == "back_flat" else lo[1]
    assert abs(reach) == pytest.approx(bases.POCKET_HALF_M - bases.BUMP_DEPTH_M)


def test_peg_clears_each_bump_at_its_clear_centre() -> None:
    """At the clear position the peg misses the bump and still fits the pocket (2 mm to spare in all)."""
    for kind in bases.BASE_KINDS:
        axis, value = bases.BaseGeometry(kind).clear_centre(PEG_RADIUS_M)
        reach = bases.POCKET_HALF_M - bases.BUMP_DEPTH_M
        assert abs(value) + PEG_RADIUS_M < reach + 1e-9 or abs(value) - PEG_RADIUS_M > -reach - 1e-9
        assert abs(value) + PEG_RADIUS_M <= bases.POCKET_HALF_M
        assert axis == ("y" if kind == "left_flat" else "x")

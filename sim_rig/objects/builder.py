"""Adds scene objects to an `MjSpec`: a free body per object with its mesh, material and contact softness."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from sim_rig.objects import geometry
from sim_rig.objects.catalogue import REFERENCE_RGB, kind
from sim_rig.scene import SceneObject

# Stiff contacts for resting on the table and being pushed: an object must not sink into the table
# when pressed. The give of a press is the gel pad's contact pairs (world.pad_timeconst) and the tactile
# image's hardness model, not this.
OBJECT_SOLREF = [0.004, 1.0]


def _yaw_quat(yaw_deg: float) -> list[float]:
    half = math.radians(yaw_deg) / 2
    return [math.cos(half), 0.0, 0.0, math.sin(half)]


def _material(spec: mujoco.MjSpec, obj: SceneObject, rgb: tuple[float, float, float], spots: float) -> str:
    """A per-object colour with jitter and speckles (ripe-banana spots, russeting, skin pores)."""
    rng = np.random.default_rng(obj.colour_seed)
    base = np.clip(np.array(rgb) * rng.uniform(0.9, 1.1, 3), 0, 1)
    name = f"{obj.name}_mat"
    spec.add_texture(name=f"{obj.name}_tex", type=mujoco.mjtTexture.mjTEXTURE_CUBE,
                     builtin=mujoco.mjtBuiltin.mjBUILTIN_FLAT, width=64, height=64, rgb1=base.tolist(),
                     rgb2=base.tolist(), mark=mujoco.mjtMark.mjMARK_RANDOM, random=max(spots, 1e-3),
                     markrgb=(base * 0.45).tolist())
    material = spec.add_material(name=name, specular=0.3, shininess=0.4)
    material.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = f"{obj.name}_tex"
    return name


def add_object(spec: mujoco.MjSpec, obj: SceneObject) -> mujoco.MjsBody:
    """Add a resolved scene object resting on the table (z = 0) as a free body named `obj.name`."""
    if obj.shore00 is None or obj.length_mm is None or obj.width_mm is None:
        raise ValueError(f"{obj.name or obj.kind}: resolve the scene first (Scene.resolve())")
    length, width = obj.length_mm / 1000, obj.width_mm / 1000
    body = spec.worldbody.add_body(name=obj.name, quat=_yaw_quat(obj.yaw_deg))
    body.add_freejoint(name=f"{obj.name}_free")
    solref = OBJECT_SOLREF
    if obj.is_reference:
        rgb = tuple(np.array(REFERENCE_RGB) * (0.8 + 0.4 * obj.shore00 / 100))
        material = _material(spec, obj, rgb, 0.0)  # type: ignore[arg-type]
        shape = {"cube": (mujoco.mjtGeom.mjGEOM_BOX, [length / 2] * 3, length / 2),
                 "sphere": (mujoco.mjtGeom.mjGEOM_SPHERE, [length / 2, 0, 0], length / 2),
                 "cylinder": (mujoco.mjtGeom.mjGEOM_CYLINDER, [width / 2, length / 2, 0], length / 2)}[obj.kind]
        geom_type, size, rest_height = shape
        body.pos = [obj.x, obj.y, rest_height + 1e-4]
        body.add_geom(name=f"{obj.name}_geom", type=geom_type, size=size, material=material, density=1100,
                      solref=solref)
        return body
    k = kind(obj.kind)
    stage = k.stage(obj.ripeness)
    if k.shape == "banana":
        vertices, faces = geometry.banana(length, width)
    else:
        vertices, faces = geometry.revolve(length, width, k.profile, k.lobes, k.flat_base)
        if k.lying:
            vertices = geometry.lay_down(vertices)
    spec.add_mesh(name=f"{obj.name}_mesh", uservert=vertices.ravel().tolist(), userface=faces.ravel().tolist())
    material = _material(spec, obj, stage.rgb, stage.spots)
    body.pos = [obj.x, obj.y, float(-vertices[:, 2].min()) + 1e-4]
    body.add_geom(name=f"{obj.name}_geom", type=mujoco.mjtGeom.mjGEOM_MESH, meshname=f"{obj.name}_mesh",
                  material=material, density=k.density, solref=solref)
    return body

"""The four MULSA packing bases (supplementary §4.1, Fig. 3) as MuJoCo geometry.

Every base is a 120 × 120 × 45 mm block with a 48 × 48 mm pocket, 35 mm deep, for a 40 mm peg. Each
carries one bump that takes 6 mm of the pocket, so the peg always passes with 2 mm to spare once it
moves the right way:

- `hard_slanted`: an L-shaped insert on the front (+x) wall, a 45° slope (6 mm run, 6 mm rise) above a
  vertical face; at the foot of the slope 42 mm are left, 2 mm more than the peg. Hard PLA.
- `soft_slanted`: the same geometry padded with sponge: a compliant contact the peg squeezes 2 mm into
  at about a newton (a 1 kg block sinks ~1 mm, against microns on PLA), and the sponge's acoustic
  material (a dull thud, no ring).
- `back_flat`, `left_flat`: a 24 mm wide flat-topped block on the back (−x) or left (+y) wall, its top
  15 mm below the rim; its position along the wall is drawn from a 7 mm range. Hard PLA.

Frames: the base's origin is the centre of its bottom face; the pocket floor is at z = 10 mm.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import mujoco
import numpy as np

BaseKind = Literal["hard_slanted", "soft_slanted", "back_flat", "left_flat"]
BASE_KINDS: tuple[BaseKind, ...] = ("hard_slanted", "soft_slanted", "back_flat", "left_flat")

HALF_WIDTH_M = 0.060
HEIGHT_M = 0.045
FLOOR_M = 0.010
POCKET_HALF_M = 0.024
BUMP_DEPTH_M = 0.006  # how far every bump reaches into the pocket
SLOPE_FOOT_M = 0.025  # slanted bump: top of the vertical face (slope from here up 6 mm)
FLAT_TOP_M = 0.030
FLAT_HALF_LEN_M = 0.012
FLAT_RANGE_M = 0.007
PLA_SOLREF = (0.004, 1.0)  # stiff printed plastic
# Sponge: solref (−stiffness, −damping) makes the contact a spring (MuJoCo scales it by the contact's
# effective mass); with the soft impedance the 2 mm the peg squeezes cost about a newton.
SPONGE_SOLREF = (-3000.0, -30.0)
SPONGE_SOLIMP = (0.5, 0.9, 0.006, 0.5, 2.0)
PLA_RGBA = (0.85, 0.85, 0.82, 1.0)
SPONGE_RGBA = (0.93, 0.82, 0.25, 1.0)


@dataclass(frozen=True)
class BaseGeometry:
    kind: BaseKind
    offset_m: float = 0.0  # flat bumps: position along the wall, within ±FLAT_RANGE_M/2

    @property
    def soft(self) -> bool:
        return self.kind == "soft_slanted"

    @property
    def material(self) -> str:
        """Acoustic material of the bump (the walls are PLA on every base)."""
        return "sponge" if self.soft else "pla"

    def clear_centre(self, peg_radius_m: float, margin_m: float = 0.6e-3) -> tuple[str, float]:
        """Axis and value the peg centre must pass (in base coordinates) to slide by the bump."""
        reach = POCKET_HALF_M - BUMP_DEPTH_M  # the bump's inner face
        if self.kind in ("hard_slanted", "soft_slanted"):
            return "x", reach - peg_radius_m - margin_m  # go back: x ≤ this
        if self.kind == "back_flat":
            return "x", -reach + peg_radius_m + margin_m  # go forward: x ≥ this
        return "y", reach - peg_radius_m - margin_m  # left bump: go right, y ≤ this


def _box(body: mujoco.MjsBody, name: str, lo: tuple[float, float, float], hi: tuple[float, float, float],
         **kw) -> mujoco.MjsGeom:
    lo_a, hi_a = np.asarray(lo), np.asarray(hi)
    return body.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_BOX, size=((hi_a - lo_a) / 2).tolist(),
                         pos=((hi_a + lo_a) / 2).tolist(), **kw)


def add_base(parent: mujoco.MjsBody, geometry: BaseGeometry, pos: tuple[float, float, float]) -> list[str]:
    """Add the base as a static child of `parent` (the scale); returns the names of its bump geoms."""
    body = parent.add_body(name="base", pos=list(pos))
    hw, h, p, f = HALF_WIDTH_M, HEIGHT_M, POCKET_HALF_M, FLOOR_M
    wall = {"rgba": list(PLA_RGBA), "solref": list(PLA_SOLREF), "mass": 0.05, "friction": [0.5, 0.005, 0.0001]}
    _box(body, "base_floor", (-hw, -hw, 0), (hw, hw, f), **wall)
    _box(body, "base_front", (p, -hw, f), (hw, hw, h), **wall)
    _box(body, "base_back", (-hw, -hw, f), (-p, hw, h), **wall)
    _box(body, "base_left", (-p, p, f), (p, hw, h), **wall)
    _box(body, "base_right", (-p, -hw, f), (p, -p, h), **wall)
    bump = dict(wall)
    if geometry.soft:
        bump.update(rgba=list(SPONGE_RGBA), solref=list(SPONGE_SOLREF), solimp=list(SPONGE_SOLIMP),
                    friction=[0.9, 0.005, 0.0001], priority=1)
    else:
        bump["rgba"] = [0.70, 0.72, 0.78, 1.0]
    d = BUMP_DEPTH_M
    if geometry.kind in ("hard_slanted", "soft_slanted"):
        face = p - d
        _box(body, "bump_face", (face, -p, f), (p, p, SLOPE_FOOT_M), **bump)
        # The slope: a box whose upper face runs from the foot (face, SLOPE_FOOT) 45° up to the wall.
        run = d * math.sqrt(2.0)
        normal = np.array([-1.0, 0.0, 1.0]) / math.sqrt(2.0)
        mid = np.array([face + d / 2, 0.0, SLOPE_FOOT_M + d / 2])
        thick = 0.004
        centre = mid - normal * thick
        body.add_geom(name="bump_slope", type=mujoco.mjtGeom.mjGEOM_BOX, size=[run / 2, p, thick],
                      pos=centre.tolist(), quat=[math.cos(-math.pi / 8), 0.0, math.sin(-math.pi / 8), 0.0], **bump)
        return ["bump_face", "bump_slope"]
    u, half = geometry.offset_m, FLAT_HALF_LEN_M
    if geometry.kind == "back_flat":
        _box(body, "bump_flat", (-p, u - half, f), (-p + d, u + half, FLAT_TOP_M), **bump)
    else:
        _box(body, "bump_flat", (u - half, p - d, f), (u + half, p, FLAT_TOP_M), **bump)
    return ["bump_flat"]


def draw_geometry(kind: BaseKind, rng: np.random.Generator) -> BaseGeometry:
    """The base of one episode: flat bumps move along their wall within a 7 mm range."""
    if kind in ("back_flat", "left_flat"):
        return BaseGeometry(kind, float(rng.uniform(-FLAT_RANGE_M / 2, FLAT_RANGE_M / 2)))
    return BaseGeometry(kind)

"""Cylindrical cups for pouring, built from primitives (MuJoCo has no hollow shapes): a floor disc and a
ring of wall boxes. Segment 0 faces +x; with 16 segments, segments 4 and 12 face ±y, so a gripper
closing along y meets two flat faces."""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco


@dataclass(frozen=True)
class CupGeometry:
    name: str
    inner_radius_m: float
    height_m: float  # inner depth
    wall_m: float = 0.0015
    floor_m: float = 0.002
    segments: int = 16
    mass_kg: float = 0.02
    rgba: tuple[float, float, float, float] = (0.9, 0.9, 0.95, 0.9)

    @property
    def volume_ml(self) -> float:
        return math.pi * self.inner_radius_m**2 * self.height_m * 1e6

    @property
    def outer_radius_m(self) -> float:
        return self.inner_radius_m + self.wall_m

    def geom_names(self) -> list[str]:
        return [f"{self.name}_floor"] + [f"{self.name}_wall{i}" for i in range(self.segments)]


# MULSA §4.2: a 150 ml cup in the gripper, a 250 ml cup fixed on the table (on the scale).
HELD_CUP = CupGeometry("held_cup", inner_radius_m=0.029, height_m=0.0568, mass_kg=0.02)
FIXED_CUP = CupGeometry("fixed_cup", inner_radius_m=0.035, height_m=0.065, mass_kg=0.03,
                        rgba=(0.85, 0.55, 0.35, 1.0))


def add_cup(body: mujoco.MjsBody, cup: CupGeometry) -> None:
    """Cup geoms on `body`, whose origin is the centre of the cup's outer bottom face."""
    n = cup.segments
    r_mid = cup.inner_radius_m + cup.wall_m / 2
    half_chord = (cup.inner_radius_m + cup.wall_m) * math.tan(math.pi / n) + 1e-4  # close the corners
    wall_mass = cup.mass_kg * 0.8 / n
    h = cup.height_m + cup.floor_m
    common = {"rgba": list(cup.rgba), "friction": [0.8, 0.005, 0.0001], "solref": [0.004, 1.0]}
    body.add_geom(name=f"{cup.name}_floor", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                  size=[cup.inner_radius_m + cup.wall_m, cup.floor_m / 2, 0], pos=[0, 0, cup.floor_m / 2],
                  mass=cup.mass_kg * 0.2, **common)
    for i in range(n):
        a = 2 * math.pi * i / n
        body.add_geom(name=f"{cup.name}_wall{i}", type=mujoco.mjtGeom.mjGEOM_BOX,
                      size=[cup.wall_m / 2, half_chord, h / 2], pos=[r_mid * math.cos(a), r_mid * math.sin(a), h / 2],
                      quat=[math.cos(a / 2), 0, 0, math.sin(a / 2)], mass=wall_mass, **common)

"""Analytic gap maps of simple objects pressed onto the gel, for tests, reports and datasets.

A gap map holds, per native pixel, the distance along the press axis from the undeformed gel
surface to the object surface: negative where they interpenetrate, +inf where the object is absent.
`press_mm` is how far the object's lowest point has been pushed past the gel surface (≤ 0: not
touching). Positions are in mm from the pad centre (x right, y down, as in the image); yaw turns
the shape about the press axis.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim_rig.tactile.config import GelSightConfig
from sim_rig.tactile.gelsight import pixel_centres_mm


def _local_coords(config: GelSightConfig, centre_mm: tuple[float, float],
                  yaw_deg: float) -> tuple[np.ndarray, np.ndarray]:
    x, y = pixel_centres_mm(config)
    c, s = np.cos(np.radians(yaw_deg)), np.sin(np.radians(yaw_deg))
    dx, dy = x - centre_mm[0], y - centre_mm[1]
    return c * dx + s * dy, -s * dx + c * dy


def _cap_height(radius_mm: float, dist_mm: np.ndarray) -> np.ndarray:
    """Height of a circle of the given radius above its lowest point at lateral distance `dist_mm`."""
    with np.errstate(invalid="ignore"):
        h = radius_mm - np.sqrt(radius_mm**2 - dist_mm**2)
    return np.where(np.abs(dist_mm) < radius_mm, h, np.inf)


@dataclass(frozen=True)
class Sphere:
    """A sphere (a lime, an orange, a ball) pressed at its pole."""

    radius_mm: float
    centre_mm: tuple[float, float] = (0.0, 0.0)

    def gap_map(self, press_mm: float, config: GelSightConfig) -> np.ndarray:
        x, y = _local_coords(config, self.centre_mm, 0.0)
        return (_cap_height(self.radius_mm, np.hypot(x, y)) - press_mm).astype(np.float32)


@dataclass(frozen=True)
class Cylinder:
    """A cylinder lying on its side (a banana, a carrot), axis in the pad plane along yaw_deg."""

    radius_mm: float
    centre_mm: tuple[float, float] = (0.0, 0.0)
    yaw_deg: float = 0.0
    length_mm: float = np.inf

    def gap_map(self, press_mm: float, config: GelSightConfig) -> np.ndarray:
        along, across = _local_coords(config, self.centre_mm, self.yaw_deg)
        gap = _cap_height(self.radius_mm, across) - press_mm
        return np.where(np.abs(along) <= self.length_mm / 2.0, gap, np.inf).astype(np.float32)


@dataclass(frozen=True)
class Box:
    """A flat face (a rubber cube): its footprint covers the pad, or shows an edge or corner when
    offset from the centre."""

    size_mm: tuple[float, float] = (30.0, 30.0)
    centre_mm: tuple[float, float] = (0.0, 0.0)
    yaw_deg: float = 0.0

    def gap_map(self, press_mm: float, config: GelSightConfig) -> np.ndarray:
        u, v = _local_coords(config, self.centre_mm, self.yaw_deg)
        inside = (np.abs(u) <= self.size_mm[0] / 2.0) & (np.abs(v) <= self.size_mm[1] / 2.0)
        return np.where(inside, -press_mm, np.inf).astype(np.float32)


@dataclass(frozen=True)
class Ellipsoid:
    """An ellipsoid (a mango, a potato, an egg) with semi-axes a, b in the pad plane and c along the press."""

    semi_axes_mm: tuple[float, float, float]
    centre_mm: tuple[float, float] = (0.0, 0.0)
    yaw_deg: float = 0.0

    def gap_map(self, press_mm: float, config: GelSightConfig) -> np.ndarray:
        a, b, c = self.semi_axes_mm
        u, v = _local_coords(config, self.centre_mm, self.yaw_deg)
        q = (u / a) ** 2 + (v / b) ** 2
        with np.errstate(invalid="ignore"):
            h = c * (1.0 - np.sqrt(1.0 - q))
        return (np.where(q < 1.0, h, np.inf) - press_mm).astype(np.float32)


Shape = Sphere | Cylinder | Box | Ellipsoid


def gap_map(shape: Shape, press_mm: float, config: GelSightConfig) -> np.ndarray:
    """Gap map (native_shape float32, mm) of `shape` pushed `press_mm` past the gel surface."""
    return shape.gap_map(press_mm, config)

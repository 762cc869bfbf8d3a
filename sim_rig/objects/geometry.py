"""Meshes for produce: surfaces of revolution from a radius profile, and a curved, ridged banana.

All meshes are in metres, centred on the object's centre; the long axis is x for kinds that lie on
the table and z for kinds that stand. Vertices and faces go straight into `MjSpec.add_mesh`.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

Profile = Callable[[np.ndarray], np.ndarray]  # t in [0, 1] along the axis → radius in [0, 1]


def _superellipse(p: float) -> Profile:
    return lambda t: np.clip(1 - np.abs(2 * t - 1) ** p, 0, None) ** (1 / p)


def _pear(t: np.ndarray) -> np.ndarray:
    bulb = np.sqrt(np.clip(1 - ((t - 0.36) / 0.36) ** 2, 0, None))
    neck = 0.58 * np.sqrt(np.clip(1 - ((t - 0.76) / 0.24) ** 2, 0, None))
    return np.maximum(bulb, neck)


def _mango(t: np.ndarray) -> np.ndarray:
    u = 2 * t - 1
    return np.sqrt(np.clip(1 - u**2, 0, None)) * (1 - 0.15 * u)


def _carrot(t: np.ndarray) -> np.ndarray:  # t = 0 at the thick top, tapering to the tip
    return np.clip(np.minimum(1.0, 6 * t) * (1 - t) ** 0.7 / 0.9, 0, 1)


def _strawberry(t: np.ndarray) -> np.ndarray:  # t = 0 at the tip, widest near the calyx
    return np.sin(np.pi * np.clip(t, 0, 1) ** 0.8) ** 0.7 * (0.55 + 0.45 * t)


def _garlic(t: np.ndarray) -> np.ndarray:  # flattened bulb with a pointed top
    u = 2 * t - 1
    return np.sqrt(np.clip(1 - u**2, 0, None)) * (1 - 0.35 * np.clip(u, 0, None) ** 1.5)


PROFILES: dict[str, Profile] = {
    "ellipsoid": _superellipse(2.0),
    "oblate": _superellipse(2.4),
    "apple": _superellipse(2.2),
    "lemon": lambda t: np.clip(1 - (2 * t - 1) ** 2, 0, None) ** 0.72,
    "pear": _pear,
    "mango": _mango,
    "pepper": _superellipse(3.0),
    "carrot": _carrot,
    "cob": _superellipse(5.0),
    "strawberry": _strawberry,
    "garlic": _garlic,
    "sphere": _superellipse(2.0),
}


def _grid_faces(rings: int, sectors: int) -> list[tuple[int, int, int]]:
    """Triangles joining `rings` rings of `sectors` vertices, plus a pole vertex at each end."""
    faces = []
    for i in range(rings - 1):
        for j in range(sectors):
            a, b = i * sectors + j, i * sectors + (j + 1) % sectors
            c, d = a + sectors, b + sectors
            faces += [(a, b, c), (b, d, c)]  # counter-clockwise seen from outside
    first_pole, last_pole = rings * sectors, rings * sectors + 1
    for j in range(sectors):
        faces.append((first_pole, (j + 1) % sectors, j))
        base = (rings - 1) * sectors
        faces.append((last_pole, base + j, base + (j + 1) % sectors))
    return faces


def revolve(length: float, width: float, profile: str, lobes: int = 0, flat_base: float = 0.0, rings: int = 24,
            sectors: int = 32) -> tuple[np.ndarray, np.ndarray]:
    """A surface of revolution along z: (vertices N×3, faces M×3). `flat_base`: the bottom fraction of the
    length pressed flat, so a standing object has a base (a round-bottomed pear tips over under a press)."""
    radius = PROFILES[profile]
    t = np.linspace(0, 1, rings + 2)[1:-1]
    theta = np.linspace(0, 2 * np.pi, sectors, endpoint=False)
    bumps = 1 + 0.08 * np.cos(lobes * theta) if lobes else np.ones_like(theta)
    r = radius(t)[:, None] * (width / 2) * bumps[None, :]
    z = np.repeat(((t - 0.5) * length)[:, None], sectors, axis=1)
    rings_xyz = np.stack([r * np.cos(theta), r * np.sin(theta), z], axis=-1).reshape(-1, 3)
    poles = np.array([[0, 0, -length / 2], [0, 0, length / 2]])
    vertices = np.vstack([rings_xyz, poles])
    if flat_base > 0:
        vertices[:, 2] = np.maximum(vertices[:, 2], (flat_base - 0.5) * length)
    return vertices, np.array(_grid_faces(rings, sectors))


def banana(length: float, width: float, bend_deg: float = 55.0, rings: int = 28,
           sectors: int = 20) -> tuple[np.ndarray, np.ndarray]:
    """A curved, five-ridged, tapered tube along x, bending in the x-y plane (lying on its side)."""
    bend = np.radians(bend_deg)
    arc_radius = length / bend
    t = np.linspace(0, 1, rings + 2)[1:-1]
    phi = (t - 0.5) * bend
    zero = np.zeros_like(phi)
    centre = np.stack([arc_radius * np.sin(phi), arc_radius * (1 - np.cos(phi)), zero], -1)
    tangent = np.stack([np.cos(phi), np.sin(phi), zero], -1)
    normal = np.stack([-np.sin(phi), np.cos(phi), zero], -1)
    binormal = np.cross(tangent, normal)
    theta = np.linspace(0, 2 * np.pi, sectors, endpoint=False)
    taper = np.sin(np.pi * t) ** 0.45 * 0.9 + 0.1
    r = (width / 2) * taper[:, None] * (1 + 0.05 * np.cos(5 * theta))[None, :]
    ring = (centre[:, None, :] + r[..., None] * (np.cos(theta)[None, :, None] * normal[:, None, :]
                                                  + np.sin(theta)[None, :, None] * binormal[:, None, :]))
    tips = np.stack([centre[0] - tangent[0] * width * 0.08, centre[-1] + tangent[-1] * width * 0.08])
    vertices = np.vstack([ring.reshape(-1, 3), tips])
    vertices -= (vertices.max(0) + vertices.min(0)) / 2  # centre the bounding box
    return vertices, np.array(_grid_faces(rings, sectors))


def lay_down(vertices: np.ndarray) -> np.ndarray:
    """Rotate a z-axis mesh so its axis lies along x."""
    return vertices[:, [2, 1, 0]] * np.array([1, 1, -1])

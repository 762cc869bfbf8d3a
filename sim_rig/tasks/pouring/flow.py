"""Beads pouring out of a tilted cup: a granular discharge model, its ballistic stream, and where it lands.

Simulating thousands of 1 mm beads as MuJoCo bodies is out of reach on this CPU (DESIGN §7: 300 beads
run at ~750 steps/s with CG; 40 g of 1 mm porcelain beads are ~32 000 of them). The pour is therefore
a continuum model of the bead bed, with beads counted individually only where they matter to the sensors:

- Retained capacity. With the cup tilted by θ the bed's free surface leans at the angle of repose α
  (glass/porcelain beads ≈ 24°), so in the cup frame its slope is θ − α, pinned at the pour lip. The bed
  the cup can hold is ∫ clip(H − (R − x)·tan(θ − α), 0, H) dA over the cup's floor, times the bulk density
  (random close packing, 0.6 × 2.4 g/cm³ porcelain).
- Discharge. What exceeds the capacity flows over the lip at rate excess / τ (τ = 0.35 s), a first-order
  avalanche: the flow dies out at a fixed tilt and restarts when the cup turns further, as on the real
  rig. Beads leave as a Poisson stream of individual beads (`bead_mass_g`).
- Stream. Beads leave the lip at `exit_speed` along the tilt and fall freely; those landing inside the
  fixed cup's opening (less one bead radius) add to its pile, the rest bounce off and are lost.

Scaling (documented in the dataset card): beads are 2 mm instead of 1 mm (10 mg instead of 1.3 mg, so
8× fewer audio clicks to synthesise); masses, grams and the bed's bulk density are kept.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

G = 9.81


@dataclass(frozen=True)
class BeadMaterial:
    bead_diameter_m: float = 2e-3
    bead_density_kg_m3: float = 2400.0  # porcelain
    packing: float = 0.6  # random close packing
    repose_deg: float = 24.0
    tau_s: float = 0.35
    exit_speed_mps: float = 0.08

    @property
    def bead_mass_g(self) -> float:
        return 1000.0 * self.bead_density_kg_m3 * math.pi / 6.0 * self.bead_diameter_m**3

    @property
    def bulk_g_per_m3(self) -> float:
        return 1000.0 * self.bead_density_kg_m3 * self.packing


@dataclass
class HeldBed:
    """The beads in the held cup (inner radius, depth in metres) and their discharge."""

    radius_m: float
    height_m: float
    grams: float
    material: BeadMaterial = field(default_factory=BeadMaterial)
    _grid: np.ndarray = field(init=False, repr=False)
    _cell: float = field(init=False, repr=False)

    def __post_init__(self) -> None:
        n = 48
        c = (np.arange(n) + 0.5) / n * 2 - 1
        xx, yy = np.meshgrid(c, c)
        inside = xx**2 + yy**2 <= 1.0
        self._grid = xx[inside] * self.radius_m  # x of floor cells, +x towards the pour lip
        self._cell = (2 * self.radius_m / n) ** 2

    def capacity_g(self, tilt_rad: float) -> float:
        """Grams of beads the cup holds at this tilt (angle of repose included)."""
        lean = max(tilt_rad - math.radians(self.material.repose_deg), 0.0)
        depth = np.clip(self.height_m - (self.radius_m - self._grid) * math.tan(min(lean, 1.55)), 0.0, self.height_m)
        return float(depth.sum() * self._cell * self.material.bulk_g_per_m3)

    def fill_m(self) -> float:
        """Bed depth with the cup upright (for the air column and the visual pile)."""
        return self.grams / self.material.bulk_g_per_m3 / (math.pi * self.radius_m**2)

    def expected_out_g(self, tilt_rad: float, dt: float, grams: float | None = None) -> float:
        held = self.grams if grams is None else grams
        excess = held - self.capacity_g(tilt_rad)
        if excess <= 0.0:
            return 0.0
        return min(held, excess * (1.0 - math.exp(-dt / self.material.tau_s)))

    def pour(self, tilt_rad: float, dt: float, rng: np.random.Generator) -> int:
        """Beads leaving over the lip during one step (removed from the bed)."""
        mean = self.expected_out_g(tilt_rad, dt) / self.material.bead_mass_g
        n = int(min(rng.poisson(mean), self.grams / self.material.bead_mass_g)) if mean > 0 else 0
        self.grams -= n * self.material.bead_mass_g
        return n

    def onset_tilt(self) -> float:
        """Smallest tilt at which the present bed starts to flow (bisection on the capacity)."""
        lo, hi = 0.0, math.radians(120.0)
        for _ in range(50):
            mid = (lo + hi) / 2
            if self.capacity_g(mid) > self.grams:
                lo = mid
            else:
                hi = mid
        return hi


def flight(lip: np.ndarray, tilt_dir: np.ndarray, landing_z: float, speed: float) -> tuple[np.ndarray, float]:
    """Where (x, y) and after how long a bead leaving `lip` along `tilt_dir` reaches height `landing_z`."""
    v = speed * np.asarray(tilt_dir, float)
    drop = max(float(lip[2]) - landing_z, 0.0)
    # z(t) = z0 + vz t − g t²/2 = landing_z
    vz = float(v[2])
    t = (vz + math.sqrt(vz * vz + 2 * G * drop)) / G
    return np.asarray(lip[:2], float) + v[:2] * t, t

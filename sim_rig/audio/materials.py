"""Acoustic materials: elastic constants, loss, restitution, modes at a reference size, surface texture.

Modal frequencies are given for one reference size and scale as f ∝ √(E/ρ) / size (every elastic wave
speed is ∝ √(E/ρ), and for a fixed shape every mode's wavelength is ∝ size). Where each figure comes
from is in README.md. Shore 00 hardness maps to a modulus with the Hertz inversion of the type-00
indenter (reference/simulation.md, first route), so the rig's GelSight and audio agree on softness.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Material:
    name: str
    young_pa: float  # Young's modulus E
    density: float  # kg/m³
    poisson: float  # ν, for the Hertz effective modulus
    loss: float  # loss factor η: each mode decays at d = π f η (1/s)
    restitution: float  # coefficient of restitution against a hard body
    ref_size_m: float  # size the modes below belong to
    modes_hz: tuple[float, ...]
    mode_amps: tuple[float, ...]  # relative excitation of each mode at a point contact
    mobility: float  # modal gain at the reference size, full scale per N·s of impulse
    roughness: float  # scrape force fluctuation as a fraction of the normal force
    texture_beta: float = 1.0  # surface profile power spectrum ∝ 1/k^β
    texture_len_m: float = 20e-6  # shortest surface wavelength the contact still feels
    layer_pitch_m: float | None = None  # 3-D print layer height: scraping adds a tone at v / pitch
    layer_depth: float = 0.0  # rms of the layer ridges relative to the random texture

    @property
    def wave_speed(self) -> float:
        """√(E/ρ), the speed every modal frequency is proportional to."""
        return float(np.sqrt(self.young_pa / self.density))

    @property
    def compliance(self) -> float:
        """(1 − ν²)/E: Hertz contact adds the two bodies' compliances."""
        return (1.0 - self.poisson**2) / self.young_pa

    def modes_at(self, size_m: float | None = None) -> np.ndarray:
        """Modal frequencies (Hz) of a body of this material with the given size."""
        scale = 1.0 if size_m is None else self.ref_size_m / size_m
        return np.asarray(self.modes_hz, dtype=np.float64) * scale

    def with_modulus(self, young_pa: float, name: str | None = None) -> Material:
        """The same material made stiffer or softer: modes move with √E, the rest stays."""
        scale = float(np.sqrt(young_pa / self.young_pa))
        return dataclasses.replace(
            self,
            name=name or f"{self.name}@{young_pa:.3g}Pa",
            young_pa=young_pa,
            modes_hz=tuple(f * scale for f in self.modes_hz),
        )


# Sources and rationale for every row: README.md, "Material table".
MATERIALS: dict[str, Material] = {
    m.name: m
    for m in (
        Material("pla", young_pa=3.5e9, density=1240.0, poisson=0.36, loss=0.02, restitution=0.6,
                 ref_size_m=0.10, modes_hz=(1900.0, 3400.0, 5300.0, 7800.0), mode_amps=(1.0, 0.7, 0.45, 0.3),
                 mobility=30.0, roughness=0.15, texture_beta=0.7, texture_len_m=5e-6,
                 layer_pitch_m=0.2e-3, layer_depth=1.5),
        Material("sponge", young_pa=25e3, density=30.0, poisson=0.3, loss=0.5, restitution=0.1,
                 ref_size_m=0.05, modes_hz=(140.0, 290.0, 480.0), mode_amps=(1.0, 0.5, 0.25),
                 mobility=2.0, roughness=0.3, texture_beta=1.5, texture_len_m=3e-3),
        Material("rubber", young_pa=2.0e6, density=1100.0, poisson=0.49, loss=0.15, restitution=0.5,
                 ref_size_m=0.05, modes_hz=(300.0, 650.0, 1100.0), mode_amps=(1.0, 0.5, 0.3),
                 mobility=6.0, roughness=0.2, texture_beta=1.5, texture_len_m=0.5e-3),
        Material("wood", young_pa=10e9, density=600.0, poisson=0.3, loss=0.01, restitution=0.5,
                 ref_size_m=0.10, modes_hz=(900.0, 2100.0, 3500.0, 5400.0), mode_amps=(1.0, 0.6, 0.4, 0.25),
                 mobility=25.0, roughness=0.25, texture_beta=1.0, texture_len_m=50e-6),
        Material("steel", young_pa=200e9, density=7850.0, poisson=0.29, loss=5e-4, restitution=0.8,
                 ref_size_m=0.10, modes_hz=(2400.0, 5600.0, 9800.0, 14200.0), mode_amps=(1.0, 0.6, 0.4, 0.25),
                 mobility=8.0, roughness=0.05, texture_beta=1.0, texture_len_m=5e-6),
        Material("glass", young_pa=70e9, density=2500.0, poisson=0.22, loss=1e-3, restitution=0.8,
                 ref_size_m=0.10, modes_hz=(2200.0, 5000.0, 8600.0, 12500.0), mode_amps=(1.0, 0.6, 0.4, 0.25),
                 mobility=12.0, roughness=0.03, texture_beta=1.0, texture_len_m=2e-6),
        Material("ceramic_cup", young_pa=100e9, density=2400.0, poisson=0.22, loss=3e-3, restitution=0.7,
                 ref_size_m=0.08, modes_hz=(1400.0, 3500.0, 6200.0, 9400.0), mode_amps=(1.0, 0.5, 0.35, 0.2),
                 mobility=15.0, roughness=0.05, texture_beta=1.0, texture_len_m=10e-6),
        Material("paper_cup", young_pa=4.0e9, density=700.0, poisson=0.3, loss=0.1, restitution=0.3,
                 ref_size_m=0.10, modes_hz=(500.0, 1300.0, 2400.0, 3800.0), mode_amps=(1.0, 0.6, 0.35, 0.2),
                 mobility=8.0, roughness=0.2, texture_beta=1.0, texture_len_m=30e-6),
        Material("fruit_soft", young_pa=0.2e6, density=980.0, poisson=0.45, loss=0.35, restitution=0.2,
                 ref_size_m=0.07, modes_hz=(170.0, 320.0, 490.0), mode_amps=(1.0, 0.4, 0.2),
                 mobility=4.0, roughness=0.15, texture_beta=1.5, texture_len_m=1e-3),
        Material("fruit_firm", young_pa=5.0e6, density=850.0, poisson=0.35, loss=0.12, restitution=0.4,
                 ref_size_m=0.075, modes_hz=(900.0, 1700.0, 2600.0), mode_amps=(1.0, 0.45, 0.25),
                 mobility=8.0, roughness=0.15, texture_beta=1.5, texture_len_m=0.3e-3),
        Material("gel", young_pa=0.43e6, density=1070.0, poisson=0.49, loss=0.3, restitution=0.3,
                 ref_size_m=0.02, modes_hz=(500.0, 1100.0, 1800.0), mode_amps=(1.0, 0.4, 0.2),
                 mobility=3.0, roughness=0.1, texture_beta=1.5, texture_len_m=0.5e-3),
    )
}


def register_material(material: Material) -> Material:
    """Add (or replace) a material so events can name it."""
    MATERIALS[material.name] = material
    return material


def get_material(material: str | Material) -> Material:
    """Resolve a material given by name (or pass a Material through)."""
    if isinstance(material, Material):
        return material
    try:
        return MATERIALS[material]
    except KeyError:
        raise KeyError(f"unknown acoustic material {material!r}; known: {sorted(MATERIALS)}") from None


# Shore 00 → E (kPa): Hertz inversion of the type-00 indenter (reference/simulation.md). Interpolated in
# log E; below 20 and above 95 the end slopes extend the table.
_SHORE00 = np.array([20.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 95.0])
_E_KPA = np.array([69.0, 155.0, 237.0, 377.0, 650.0, 1324.0, 4109.0, 12140.0])

# Soft bodies a Shore 00 reading can describe, ordered by modulus; a reading borrows the nearest
# one's density, loss and texture, with its own modulus.
_SHORE_FAMILY = ("sponge", "fruit_soft", "gel", "rubber", "fruit_firm")


def shore00_to_modulus(shore00: float) -> float:
    """Young's modulus (Pa) of a body with the given Shore 00 hardness."""
    s = float(shore00)
    log_e = np.log(_E_KPA)
    if s <= _SHORE00[0]:
        slope = (log_e[1] - log_e[0]) / (_SHORE00[1] - _SHORE00[0])
        value = log_e[0] + slope * (s - _SHORE00[0])
    elif s >= _SHORE00[-1]:
        slope = (log_e[-1] - log_e[-2]) / (_SHORE00[-1] - _SHORE00[-2])
        value = log_e[-1] + slope * (s - _SHORE00[-1])
    else:
        value = float(np.interp(s, _SHORE00, log_e))
    return float(np.exp(value) * 1e3)


def material_for_shore00(shore00: float) -> Material:
    """An acoustic material for produce or a reference object of known Shore 00 hardness.

    The modulus comes from `shore00_to_modulus`; density, loss, restitution and texture from the
    nearest (in log E) soft material of the table, its modes moved to the new modulus.
    """
    young = shore00_to_modulus(shore00)
    family = [MATERIALS[n] for n in _SHORE_FAMILY]
    base = min(family, key=lambda m: abs(np.log(m.young_pa / young)))
    return base.with_modulus(young, name=f"shore00_{float(shore00):g}")

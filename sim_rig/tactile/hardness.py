"""Shore 00 hardness → Young's modulus, and how an indentation splits between gel and object.

Route: the Hertz inversion of the type-00 durometer indenter (simulation.md), i.e. the modulus for
which a Hertz contact of the 00 indenter's spherical tip under its spring force reaches the depth a
reading implies. Chosen over Shore A → Gent because it is the same contact model the gel/object
split uses (one consistent physics), it is defined on the 00 scale directly (no A↔00 table, which
is coarse and only starts at 00 45), and it spans the full 20–95 range the hardness models target.
The two routes disagree 2–3× only above 00 85, where both say the object is far stiffer than
the gel, so the split (the thing the images show) barely changes.

Between table points log E is interpolated linearly in Shore; outside 20–95 the end segments are
extended, and readings are clamped to the scale (0–100).
"""

from __future__ import annotations

import numpy as np

# Shore 00 reading → E in kPa (Hertz inversion of the type-00 indenter)
_SHORE00 = np.array([20.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 95.0])
_E_KPA = np.array([69.0, 155.0, 237.0, 377.0, 650.0, 1324.0, 4109.0, 12140.0])
_LOG_E = np.log(_E_KPA)

POISSON_GEL = 0.5  # silicone elastomer: incompressible
POISSON_OBJECT = 0.5  # fruit flesh and rubber are nearly incompressible too


def shore00_to_young_mpa(shore00: float | np.ndarray) -> float | np.ndarray:
    """Young's modulus (MPa) of a material with the given Shore 00 reading."""
    s = np.clip(np.asarray(shore00, dtype=np.float64), 0.0, 100.0)
    # np.interp clamps at the ends; extend the first and last segments instead
    lo = _LOG_E[0] + (s - _SHORE00[0]) * (_LOG_E[1] - _LOG_E[0]) / (_SHORE00[1] - _SHORE00[0])
    hi = _LOG_E[-1] + (s - _SHORE00[-1]) * (_LOG_E[-1] - _LOG_E[-2]) / (_SHORE00[-1] - _SHORE00[-2])
    log_e = np.where(s < _SHORE00[0], lo, np.where(s > _SHORE00[-1], hi, np.interp(s, _SHORE00, _LOG_E)))
    e_mpa = np.exp(log_e) / 1000.0
    return float(e_mpa) if e_mpa.ndim == 0 else e_mpa


def compliance(young_mpa: float, poisson: float) -> float:
    """Hertz compliance k = (1 − ν²)/E in 1/MPa; the contact modulus of two bodies is 1/(k₁ + k₂)."""
    if young_mpa <= 0.0:
        raise ValueError(f"Young's modulus must be positive, got {young_mpa}")
    return (1.0 - poisson**2) / young_mpa


def gel_share(gel_young_mpa: float, shore00: float, gel_poisson: float = POISSON_GEL,
              object_poisson: float = POISSON_OBJECT) -> float:
    """Fraction of a commanded interpenetration the gel takes: k_gel / (k_gel + k_obj).

    Two elastic bodies in series share the approach by their compliances, so a soft object takes
    most of it (a faint, flat imprint) and a hard one leaves a deep, sharp one.
    """
    k_gel = compliance(gel_young_mpa, gel_poisson)
    k_obj = compliance(float(shore00_to_young_mpa(shore00)), object_poisson)
    return k_gel / (k_gel + k_obj)


def contact_modulus_mpa(gel_young_mpa: float, shore00: float, gel_poisson: float = POISSON_GEL,
                        object_poisson: float = POISSON_OBJECT) -> float:
    """Hertz contact modulus E* (MPa) of gel against object: 1/E* = k_gel + k_obj."""
    k_gel = compliance(gel_young_mpa, gel_poisson)
    k_obj = compliance(float(shore00_to_young_mpa(shore00)), object_poisson)
    return 1.0 / (k_gel + k_obj)


def hertz_force_n(interpenetration_mm: np.ndarray, pixel_area_mm2: float, contact_modulus: float) -> float:
    """Normal force (N) of an interpenetration map by its equivalent paraboloid.

    For a paraboloid of radius R at approach δ, the overlap volume is V = πRδ², so R = V/(πδ²) and
    Hertz's F = (4/3)E*√R·δ^1.5 = (4/3)E*√(Vδ/π). Exact for spheres, an estimate of the right order
    for other shapes (a flat punch gives 2E*aδ, this gives (4/3)E*aδ).
    """
    delta = float(interpenetration_mm.max(initial=0.0))
    if delta <= 0.0:
        return 0.0
    volume = float(interpenetration_mm.sum(dtype=np.float64)) * pixel_area_mm2
    return 4.0 / 3.0 * contact_modulus * float(np.sqrt(volume * delta / np.pi))

"""Shore 00 → modulus and the Hertz split between gel and object."""

from __future__ import annotations

import numpy as np
import pytest

from sim_rig.tactile.hardness import contact_modulus_mpa, gel_share, hertz_force_n, shore00_to_young_mpa


def test_table_points_and_monotone() -> None:
    assert shore00_to_young_mpa(20) == pytest.approx(0.069)
    assert shore00_to_young_mpa(95) == pytest.approx(12.14)
    e = shore00_to_young_mpa(np.arange(0, 101))
    assert np.all(np.diff(e) > 0)


def test_split_matches_the_recipe_figures() -> None:
    # simulation.md: 0.43 MPa gel, 2 mm press → 0.28 mm at Shore 00 20, 1.93 mm at 00 95
    assert 2.0 * gel_share(0.43, 20) == pytest.approx(0.28, abs=0.005)
    assert 2.0 * gel_share(0.43, 95) == pytest.approx(1.93, abs=0.005)


def test_hertz_force_of_a_sphere_map() -> None:
    # paraboloid interpenetration δ0 − r²/2R on a fine grid → F = (4/3) E* √R δ0^1.5
    radius, delta0, pitch = 20.0, 0.5, 0.02
    x = np.arange(-6.0, 6.0, pitch) + pitch / 2
    xx, yy = np.meshgrid(x, x)
    overlap = np.maximum(delta0 - (xx**2 + yy**2) / (2 * radius), 0.0)
    e_star = contact_modulus_mpa(0.43, 60)
    expected = 4.0 / 3.0 * e_star * np.sqrt(radius) * delta0**1.5
    assert hertz_force_n(overlap, pitch * pitch, e_star) == pytest.approx(expected, rel=0.01)
    assert hertz_force_n(np.zeros((4, 4)), 1.0, e_star) == 0.0

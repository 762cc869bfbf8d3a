"""The acoustic material table, its scaling laws, the Shore 00 mapping and Hertz contact times."""

from __future__ import annotations

import numpy as np
import pytest

from sim_rig.audio import MATERIALS, get_material, material_for_shore00, shore00_to_modulus
from sim_rig.audio.modal import effective_modulus, hertz_contact_time

REQUIRED = ("pla", "sponge", "rubber", "wood", "steel", "glass", "ceramic_cup", "paper_cup", "fruit_soft",
            "fruit_firm", "gel")


def test_table_has_every_material_with_sane_values() -> None:
    for name in REQUIRED:
        m = MATERIALS[name]
        assert m.young_pa > 0 and m.density > 0 and 0 < m.loss < 1 and 0 <= m.poisson < 0.5
        assert len(m.modes_hz) == len(m.mode_amps) >= 3
        assert list(m.modes_hz) == sorted(m.modes_hz)


def test_modes_scale_inversely_with_size_and_with_root_modulus() -> None:
    pla = get_material("pla")
    np.testing.assert_allclose(pla.modes_at(pla.ref_size_m / 2), 2 * np.asarray(pla.modes_hz))
    stiffer = pla.with_modulus(4 * pla.young_pa)
    np.testing.assert_allclose(stiffer.modes_hz, 2 * np.asarray(pla.modes_hz))


def test_hard_materials_ring_higher_and_longer_than_soft_ones() -> None:
    hard, soft = get_material("pla"), get_material("sponge")
    assert hard.wave_speed > 20 * soft.wave_speed
    assert hard.modes_hz[0] > 5 * soft.modes_hz[0]
    assert hard.loss < soft.loss / 10


def test_hertz_contact_times_match_the_recipe() -> None:
    # A 50 g peg at 0.1 m/s: ~0.6 ms on PLA, ~50 ms on a sponge (reference/simulation.md).
    pla, sponge = get_material("pla"), get_material("sponge")
    t_hard = float(hertz_contact_time(0.05, 0.02, effective_modulus(pla, pla), 0.1))
    t_soft = float(hertz_contact_time(0.05, 0.02, effective_modulus(pla, sponge), 0.1))
    assert 0.4e-3 < t_hard < 0.8e-3
    assert 35e-3 < t_soft < 70e-3


def test_shore00_modulus_follows_the_hertz_inversion_table() -> None:
    for shore, kpa in ((20, 69), (50, 237), (80, 1324), (95, 12140)):
        assert shore00_to_modulus(shore) == pytest.approx(kpa * 1e3, rel=1e-9)
    values = [shore00_to_modulus(s) for s in range(10, 100, 5)]
    assert all(b > a for a, b in zip(values, values[1:], strict=False))


def test_material_for_shore00_gets_stiffer_and_higher_pitched() -> None:
    soft, firm = material_for_shore00(30), material_for_shore00(88)
    assert soft.young_pa < firm.young_pa
    assert soft.modes_hz[0] < firm.modes_hz[0]
    assert soft.name == "shore00_30"
    # Its own modulus, the nearest soft family member's density and loss.
    assert material_for_shore00(95).density == get_material("fruit_firm").density


def test_unknown_material_names_the_known_ones() -> None:
    with pytest.raises(KeyError, match="pla"):
        get_material("unobtainium")

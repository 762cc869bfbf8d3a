"""Surface profiles for scraping: a 1/k^β random texture per material plus 3-D-print layer ridges.

The profile is a function of position along the surface, so reading it at the sliding speed turns
spatial roughness into sound (a wavelength λ sounds at v/λ) and successive control steps of one slide
join without a seam. Tables are periodic (FFT-synthesised), seeded per material, with the layer ridges
baked in when the layer pitch divides the table period (0.2 mm does).
"""

from __future__ import annotations

import zlib
from functools import lru_cache

import numpy as np

from sim_rig.audio.materials import Material

TABLE_LEN = 128_000  # 2^10·5^3: a fast FFT size that many layer pitches divide
TABLE_DX_M = 2e-6  # 2 µm: finer than one sample of travel at 0.1 m/s (2.3 µm); 0.256 m period
PERIOD_M = TABLE_LEN * TABLE_DX_M
_LAYER_RMS = float(np.sqrt(0.5 - 4 / np.pi**2))  # rms of |sin| − 2/π


def _ridges(positions_m: np.ndarray, material: Material) -> np.ndarray:
    """Rounded layer ridges of period `layer_pitch_m` with rms `layer_depth`: the tone at v / pitch."""
    assert material.layer_pitch_m is not None
    shape = np.abs(np.sin(np.pi * positions_m / material.layer_pitch_m)) - 2 / np.pi
    return (material.layer_depth / _LAYER_RMS) * shape


def _bakes_layers(material: Material) -> bool:
    if not material.layer_pitch_m or material.layer_depth <= 0:
        return False
    periods = PERIOD_M / material.layer_pitch_m
    return abs(periods - round(periods)) < 1e-6


@lru_cache(maxsize=64)
def _table(material: Material, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """(profile at every table point, difference to the next point) for linear interpolation."""
    rng = np.random.default_rng([seed, 2, zlib.crc32(material.name.encode())])
    k = np.fft.rfftfreq(TABLE_LEN, d=TABLE_DX_M)  # cycles per metre
    k[0] = 1.0
    # Power ∝ 1/k^β, softened where the contact patch averages out wavelengths below texture_len.
    amp = k ** (-material.texture_beta / 2) / (1.0 + (k * material.texture_len_m) ** 2)
    amp[0] = 0.0
    spec = amp * (rng.standard_normal(k.size) + 1j * rng.standard_normal(k.size))
    table = np.fft.irfft(spec, n=TABLE_LEN)
    table /= np.sqrt(np.mean(table**2))
    if _bakes_layers(material):
        table += _ridges(np.arange(TABLE_LEN) * TABLE_DX_M, material)
    closed = np.append(table, table[0])  # the period closes on itself
    return closed[:-1], np.diff(closed)


def surface_profile(material: Material, positions_m: np.ndarray, seed: int) -> np.ndarray:
    """Unit-rms random texture plus layer ridges (rms `layer_depth`) at the given positions."""
    values, slopes = _table(material, seed)
    idx = np.mod(positions_m * (1.0 / TABLE_DX_M), TABLE_LEN)
    i = idx.astype(np.int64)  # linear interpolation by hand: np.interp would need the whole grid
    np.minimum(i, TABLE_LEN - 1, out=i)  # float rounding can land a hair short of a full period
    profile = values[i] + (idx - i) * slopes[i]
    if material.layer_pitch_m and material.layer_depth > 0 and not _bakes_layers(material):
        profile += _ridges(positions_m, material)
    return profile

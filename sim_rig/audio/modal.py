"""Modal synthesis pieces: Hertz contact pulses and a bank of damped resonators run block-recursively.

A mode with impulse response a·e^(−d t)·sin(2π f t) is the imaginary part of the one-pole recursion
z[n] = p·z[n−1] + x[n]/fs with p = e^((−d + 2πi f)/fs). Within a block of B samples the recursion
has the closed form z[j] = p^j·(p·z[−1] + Σ_{i≤j} p^(−i)·x[i]), i.e. one cumulative sum per block and
no per-sample Python loop. Blocks sit on a fixed absolute grid and the running sum is carried across
partial reads with the same sequential `np.cumsum`, so pulling audio in any chunk sizes gives exactly
the same floats as one offline pass.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from sim_rig.audio.materials import Material

MAX_DECAY_PER_S = 2.0e4  # modes dying faster than this (50 µs) are inaudible; capping keeps p^(−B) finite
_SILENT = 1e-7  # full scale (−140 dBFS, far under any ADC): a bank this quiet is set exactly to zero


def effective_modulus(a: Material, b: Material) -> float:
    """Hertz E*: 1/E* = (1 − ν₁²)/E₁ + (1 − ν₂²)/E₂."""
    return 1.0 / (a.compliance + b.compliance)


def hertz_contact_time(mass_kg: ArrayLike, radius_m: float, e_star: float, speed_mps: ArrayLike) -> np.ndarray:
    """Duration (s) of an elastic sphere-on-flat impact: 2.87·(m²/(R·E*²·v))^(1/5) (arrays welcome)."""
    speed = np.maximum(np.asarray(speed_mps, dtype=np.float64), 1e-4)
    mass = np.asarray(mass_kg, dtype=np.float64)
    return 2.87 * (mass**2 / (radius_m * e_star**2 * speed)) ** 0.2


def half_sine_pulses(
    starts_s: np.ndarray, durations_s: np.ndarray, impulses: np.ndarray, sample_rate: int
) -> tuple[np.ndarray, np.ndarray]:
    """Half-sine force pulses as per-sample mean force (N): returns (absolute sample index, value).

    Each sample holds the exact integral of the pulse over that sample, so the impulse ∫F dt is kept
    even for pulses shorter than one sample (steel on steel, beads) and the sampled spectrum is not
    aliased by point sampling. An index may repeat; sum repeats (np.bincount).
    """
    t0 = np.asarray(starts_s, dtype=np.float64) * sample_rate  # in samples
    dur = np.maximum(np.asarray(durations_s, dtype=np.float64) * sample_rate, 1e-6)
    value = np.asarray(impulses, dtype=np.float64) * sample_rate  # impulse / sample length
    first = np.floor(t0)
    count = (np.ceil(t0 + dur) - first).astype(np.int64)
    if int(count.sum()) == count.size:  # every pulse inside one sample: all of it lands there
        return first.astype(np.int64), value
    owner = np.repeat(np.arange(count.size), count)
    offset = np.arange(owner.size) - np.repeat(np.cumsum(count) - count, count)
    rel = (first - t0)[owner] + offset  # each sample's start relative to its pulse's start
    d = dur[owner]
    # ∫ sin(π u/T) du over the sample ∩ [0, T], as a fraction of the whole pulse (2T/π).
    lo = np.minimum(np.maximum(rel, 0.0), d)
    hi = np.minimum(np.maximum(rel + 1.0, 0.0), d)
    frac = (np.cos(np.pi * lo / d) - np.cos(np.pi * hi / d)) * 0.5
    return first.astype(np.int64)[owner] + offset, frac * value[owner]


def _powers(s: np.ndarray, block: int, split: int = 32) -> np.ndarray:
    """exp(s·j) for j < block as an outer product of two short tables: 2·√B exps per mode, not B."""
    coarse = np.exp(s[:, None] * (split * np.arange(-(-block // split))))
    fine = np.exp(s[:, None] * np.arange(split))
    return (coarse[:, :, None] * fine[:, None, :]).reshape(s.size, -1)[:, :block]


class ModalBank:
    """Parallel damped resonators y = Σ a_k e^(−d_k t) sin(2π f_k t) driven by a force signal (N)."""

    def __init__(self, freqs_hz: np.ndarray, decay_per_s: np.ndarray, gains: np.ndarray, sample_rate: int,
                 block: int) -> None:
        freqs = np.asarray(freqs_hz, dtype=np.float64)
        keep = freqs < 0.48 * sample_rate  # modes above Nyquist would alias
        freqs = freqs[keep]
        decay = np.minimum(np.asarray(decay_per_s, dtype=np.float64)[keep], MAX_DECAY_PER_S)
        gains = np.asarray(gains, dtype=np.float64)[keep] / sample_rate  # x[n]/fs is the impulse
        s = (-decay + 2j * np.pi * freqs) / sample_rate
        power = _powers(s, block)
        self.pole = np.exp(s)
        self._gpow = gains[:, None] * power  # a_k·p^j: output is Im(a_k z), so fold a_k in once
        self._pow_end = power[:, -1].copy()  # p^(B−1), for the state at the end of a block
        self._inv = _powers(-s, block)  # p^(−j)
        self._gains = gains
        self._carry = np.zeros(freqs.size, dtype=np.complex128)  # p · z at the end of the last block
        self._sum = np.zeros(freqs.size, dtype=np.complex128)  # running Σ p^(−i) x[i] in this block
        self.block = block
        self.idle = True  # state exactly zero: the bank may be skipped, its output is all zeros

    def process(self, x: np.ndarray | None, j0: int, n: int) -> np.ndarray:
        """Output for block positions [j0, j0 + n) given the excitation there (None: all zero)."""
        if x is None:
            # A cumsum over zeros leaves every running sum at self._sum: build that directly and then
            # do exactly the operations below, so skipping the zeros changes no bit of the output.
            sums = np.empty((self._sum.size, n), dtype=np.complex128)
            sums[:] = self._sum[:, None]
        else:
            self.idle = False
            sums = self._inv[:, j0:j0 + n] * x
            sums[:, 0] += self._sum
            np.cumsum(sums, axis=1, out=sums)
            self._sum = sums[:, -1].copy()
        sums += self._carry[:, None]
        sums *= self._gpow[:, j0:j0 + n]
        return sums.imag.sum(axis=0)

    def end_block(self) -> None:
        """Carry the state into the next block; flush to exact zero once inaudible."""
        state = self._pow_end * (self._carry + self._sum)  # z at the block's last sample
        self.idle = bool(np.all(np.abs(state * self._gains) < _SILENT))
        self._carry = np.zeros_like(state) if self.idle else self.pole * state
        self._sum = np.zeros_like(self._sum)


class Highpass:
    """First-order high-pass (the microphone preamp's DC block), run block-recursively like ModalBank.

    w[n] = x[n] + R·w[n−1], y[n] = w[n] − w[n−1]: zero gain at DC, unity at high frequency.
    """

    def __init__(self, cutoff_hz: float, sample_rate: int, block: int) -> None:
        s = np.array([-2.0 * np.pi * cutoff_hz / sample_rate + 0j])
        self.pole = float(np.exp(s.real[0]))
        self._pow = _powers(s, block)[0].real  # R^j
        self._inv = _powers(-s, block)[0].real  # R^(−j)
        self._pow_end = float(self._pow[-1])
        self._carry = 0.0  # R · w at the end of the last block
        self._sum = 0.0
        self._prev = 0.0  # w at the sample before the next one
        self.block = block
        self.idle = True  # state exactly zero: with zero input the output is exactly zero

    def process(self, x: np.ndarray, j0: int) -> np.ndarray:
        self.idle = False
        n = x.size
        w = self._inv[j0:j0 + n] * x
        w[0] += self._sum
        np.cumsum(w, out=w)
        self._sum = float(w[-1])
        w += self._carry
        w *= self._pow[j0:j0 + n]
        y = np.empty_like(w)
        y[0] = w[0] - self._prev
        np.subtract(w[1:], w[:-1], out=y[1:])
        self._prev = float(w[-1])
        return y

    def end_block(self) -> None:
        self._carry = self.pole * (self._pow_end * (self._carry + self._sum))
        self._sum = 0.0
        if abs(self._carry) < _SILENT and abs(self._prev) < _SILENT:
            self._carry = self._prev = 0.0
            self.idle = True

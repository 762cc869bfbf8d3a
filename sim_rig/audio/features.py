"""Audio features in NumPy for tests and reports: STFT, spectral centroid, dominant frequency, log-mel.

`log_mel` follows the MULSA front end (torchaudio MelSpectrogram defaults: periodic Hann window,
centred reflect padding, power 2, HTK mel scale, no filter normalisation; then log(mel + 1e-8)), so a
NumPy-side check and the policy's torch features agree.
"""

from __future__ import annotations

import numpy as np


def stft_power(x: np.ndarray, n_fft: int = 2048, hop: int = 512, center: bool = True) -> np.ndarray:
    """Power spectrogram |X|², shape (frames, n_fft // 2 + 1), periodic Hann window."""
    x = np.asarray(x, dtype=np.float64)
    if center:
        pad = n_fft // 2
        x = np.pad(x, pad, mode="reflect" if x.size > pad else "constant")
    if x.size < n_fft:
        x = np.pad(x, (0, n_fft - x.size))
    window = 0.5 - 0.5 * np.cos(2 * np.pi * np.arange(n_fft) / n_fft)
    frames = np.lib.stride_tricks.sliding_window_view(x, n_fft)[::hop]
    return np.abs(np.fft.rfft(frames * window, axis=1)) ** 2


def spectral_centroid(x: np.ndarray, sample_rate: int, n_fft: int = 2048, hop: int = 512) -> float:
    """Energy-weighted spectral centroid (Hz) over the whole clip: loud frames count, silent ones don't."""
    power = stft_power(x, n_fft, hop)
    freqs = np.fft.rfftfreq(n_fft, 1.0 / sample_rate)
    total = power.sum()
    return float((power * freqs).sum() / total) if total > 0 else 0.0


def frame_centroids(x: np.ndarray, sample_rate: int, n_fft: int = 2048, hop: int = 512) -> np.ndarray:
    """Spectral centroid (Hz) of every STFT frame (0 for silent frames)."""
    power = stft_power(x, n_fft, hop)
    freqs = np.fft.rfftfreq(n_fft, 1.0 / sample_rate)
    total = power.sum(axis=1)
    return np.where(total > 0, (power * freqs).sum(axis=1) / np.maximum(total, 1e-300), 0.0)


def dominant_frequency(x: np.ndarray, sample_rate: int, fmin: float = 20.0, fmax: float | None = None,
                       smooth_hz: float = 0.0) -> float:
    """Frequency (Hz) of the strongest peak of the whole clip's spectrum within [fmin, fmax].

    `smooth_hz` averages the spectrum over that width first, so a broad resonance (an air column)
    wins over one narrow line, and parabolic interpolation refines the peak below one bin.
    """
    x = np.asarray(x, dtype=np.float64)
    window = np.hanning(x.size)
    spec = np.abs(np.fft.rfft(x * window)) ** 2
    freqs = np.fft.rfftfreq(x.size, 1.0 / sample_rate)
    bin_hz = freqs[1]
    width = int(smooth_hz / bin_hz)
    if width > 1:
        spec = np.convolve(spec, np.ones(width) / width, mode="same")
    band = (freqs >= fmin) & (freqs <= (fmax if fmax is not None else sample_rate / 2))
    idx = np.flatnonzero(band)
    k = int(idx[np.argmax(spec[idx])])
    if 0 < k < spec.size - 1:
        a, b, c = np.log(spec[k - 1 : k + 2] + 1e-300)
        denom = a - 2 * b + c
        shift = 0.5 * (a - c) / denom if denom != 0 else 0.0
        return float((k + shift) * bin_hz)
    return float(freqs[k])


def hz_to_mel(f: np.ndarray | float) -> np.ndarray:
    return 2595.0 * np.log10(1.0 + np.asarray(f, dtype=np.float64) / 700.0)


def mel_to_hz(m: np.ndarray | float) -> np.ndarray:
    return 700.0 * (10.0 ** (np.asarray(m, dtype=np.float64) / 2595.0) - 1.0)


def mel_filterbank(n_mels: int, n_fft: int, sample_rate: int, fmin: float = 0.0,
                   fmax: float | None = None) -> np.ndarray:
    """Triangular HTK mel filters, shape (n_mels, n_fft // 2 + 1), as torchaudio builds them."""
    fmax = sample_rate / 2 if fmax is None else fmax
    freqs = np.linspace(0.0, sample_rate / 2, n_fft // 2 + 1)
    edges = mel_to_hz(np.linspace(hz_to_mel(fmin), hz_to_mel(fmax), n_mels + 2))
    lower = (freqs[None, :] - edges[:-2, None]) / (edges[1:-1] - edges[:-2])[:, None]
    upper = (edges[2:, None] - freqs[None, :]) / (edges[2:] - edges[1:-1])[:, None]
    return np.maximum(0.0, np.minimum(lower, upper))


def log_mel(x: np.ndarray, sample_rate: int, n_fft: int = 400, hop: int = 160, n_mels: int = 64,
            eps: float = 1e-8) -> np.ndarray:
    """log(mel power + eps), shape (n_mels, frames): the MULSA audio input at 16 kHz by default."""
    power = stft_power(x, n_fft, hop)
    return np.log(mel_filterbank(n_mels, n_fft, sample_rate) @ power.T + eps)


def resample(x: np.ndarray, rate_in: int, rate_out: int) -> np.ndarray:
    """Band-limited resampling by FFT (e.g. 44.1 kHz → 16 kHz for the MULSA front end)."""
    x = np.asarray(x, dtype=np.float64)
    n_out = int(round(x.size * rate_out / rate_in))
    spec = np.fft.rfft(x)
    keep = min(spec.size, n_out // 2 + 1)
    out_spec = np.zeros(n_out // 2 + 1, dtype=np.complex128)
    out_spec[:keep] = spec[:keep]
    return np.fft.irfft(out_spec, n=n_out) * (n_out / x.size)

"""NumPy audio features: centroid, dominant frequency, log-mel, resampling."""

from __future__ import annotations

import numpy as np

from sim_rig.audio.features import (
    dominant_frequency,
    frame_centroids,
    log_mel,
    mel_filterbank,
    resample,
    spectral_centroid,
)

FS = 44100


def tone(freq: float, seconds: float = 0.5, fs: int = FS) -> np.ndarray:
    return np.sin(2 * np.pi * freq * np.arange(int(seconds * fs)) / fs)


def test_centroid_and_dominant_frequency_of_a_tone() -> None:
    assert abs(spectral_centroid(tone(1000.0), FS) - 1000.0) < 30.0
    assert abs(dominant_frequency(tone(1234.5), FS) - 1234.5) < 1.0
    assert np.all(np.abs(frame_centroids(tone(3000.0), FS)[2:-2] - 3000.0) < 50.0)


def test_log_mel_has_the_mulsa_shape_and_puts_a_tone_in_the_right_band() -> None:
    x = tone(2000.0, seconds=3.0, fs=16000)
    features = log_mel(x, 16000)
    assert features.shape == (64, 301)  # 3 s, hop 160, centred frames
    bank = mel_filterbank(64, 400, 16000)
    target = int(np.argmax(bank[:, int(round(2000 / 40))]))  # 40 Hz bins at n_fft 400
    assert abs(int(np.argmax(features[:, 150])) - target) <= 1
    assert np.isfinite(features).all()


def test_resample_keeps_the_pitch() -> None:
    y = resample(tone(440.0, seconds=1.0), FS, 16000)
    assert y.size == 16000
    assert abs(dominant_frequency(y, 16000) - 440.0) < 1.0

"""Log-mel features against a direct numpy DFT + mel computation, and the seed §8 audio ablations."""

import numpy as np
import pytest
import torch

from services.mulsa.policy.audio import LogMel, mel_filterbank, split_chunks


def reference_filterbank(n_freqs: int, n_mels: int, sr: int) -> np.ndarray:
    """HTK triangles written out bin by bin (torchaudio's melscale_fbanks with its defaults)."""
    def to_mel(f: float) -> float:
        return 2595.0 * np.log10(1.0 + f / 700.0)

    def to_hz(m: float) -> float:
        return 700.0 * (10.0 ** (m / 2595.0) - 1.0)

    edges = [to_hz(m) for m in np.linspace(to_mel(0.0), to_mel(sr / 2), n_mels + 2)]
    fb = np.zeros((n_freqs, n_mels))
    for k in range(n_freqs):
        f = k * (sr / 2) / (n_freqs - 1)
        for m in range(n_mels):
            lo, mid, hi = edges[m], edges[m + 1], edges[m + 2]
            if lo <= f <= mid:
                fb[k, m] = (f - lo) / (mid - lo)
            elif mid < f <= hi:
                fb[k, m] = (hi - f) / (hi - mid)
    return fb


def reference_logmel(x: np.ndarray, sr: int = 16000, n_fft: int = 400, hop: int = 160, n_mels: int = 64,
                     frames: int = 300) -> np.ndarray:
    """Centred frames (reflect padding), periodic Hann window, an explicit DFT sum, power, mel, log."""
    padded = np.pad(x.astype(np.float64), n_fft // 2, mode="reflect")
    n = np.arange(n_fft)
    window = 0.5 - 0.5 * np.cos(2 * np.pi * n / n_fft)
    k = np.arange(n_fft // 2 + 1)[:, None]
    dft = np.exp(-2j * np.pi * k * n[None, :] / n_fft)  # (freqs, n_fft)
    starts = np.arange(frames) * hop
    segments = np.stack([padded[s: s + n_fft] * window for s in starts], axis=1)  # (n_fft, frames)
    power = np.abs(dft @ segments) ** 2
    return np.log(reference_filterbank(n_fft // 2 + 1, n_mels, sr).T @ power + 1e-8)


def test_filterbank_matches_the_reference() -> None:
    np.testing.assert_allclose(mel_filterbank(201, 64, 16000).numpy(), reference_filterbank(201, 64, 16000),
                               atol=1e-6)


def test_logmel_matches_a_direct_dft_reference() -> None:
    rng = np.random.default_rng(3)
    t = np.arange(48000) / 16000
    x = (0.3 * np.sin(2 * np.pi * 440 * t) + 0.05 * rng.standard_normal(48000)).astype(np.float32)
    ours = LogMel()(torch.from_numpy(x)).numpy()
    assert ours.shape == (64, 300)
    reference = reference_logmel(x)
    # float32 STFT vs float64 DFT: compare where there is energy (log of ~0 amplifies rounding)
    np.testing.assert_allclose(ours, reference, atol=2e-3, rtol=1e-3)


def test_a_pure_tone_lands_in_its_mel_band() -> None:
    t = np.arange(48000) / 16000
    for freq in (1000.0, 2000.0, 4000.0):  # on DFT bins (40 Hz apart)
        spec = LogMel()(torch.from_numpy(np.sin(2 * np.pi * freq * t).astype(np.float32)))
        fb = reference_filterbank(201, 64, 16000)
        expected = int(np.argmax(fb[int(round(freq / 40))]))  # 40 Hz per DFT bin at n_fft 400
        assert int(spec.mean(dim=-1).argmax()) == expected


def test_frequency_only_keeps_relative_spectra_and_magnitude_only_is_flat() -> None:
    rng = np.random.default_rng(0)
    x = torch.from_numpy(rng.standard_normal((2, 48000)).astype(np.float32))
    full = torch.exp(LogMel("full")(x).double()) - 1e-8
    freq = torch.exp(LogMel("frequency")(x).double()) - 1e-8
    mag = torch.exp(LogMel("magnitude")(x).double()) - 1e-8
    torch.testing.assert_close(freq.sum(dim=-2), torch.ones(2, 300, dtype=torch.float64), rtol=1e-4, atol=1e-4)
    torch.testing.assert_close(freq, full / full.sum(dim=-2, keepdim=True), rtol=1e-4, atol=1e-9)
    torch.testing.assert_close(mag, full.sum(dim=-2, keepdim=True).expand_as(full), rtol=1e-4, atol=1e-6)
    # scaling the waveform changes nothing in frequency-only audio but everything in magnitude-only
    torch.testing.assert_close(LogMel("frequency")(3 * x), LogMel("frequency")(x), atol=1e-3, rtol=0)
    assert (LogMel("magnitude")(3 * x) - LogMel("magnitude")(x)).mean() == pytest.approx(np.log(9), abs=1e-3)


def test_chunks_are_consecutive_fifty_frame_windows() -> None:
    logmel = torch.arange(2 * 64 * 300, dtype=torch.float32).reshape(2, 64, 300)
    chunks = split_chunks(logmel, 6)
    assert chunks.shape == (2, 6, 1, 64, 50)
    for i in range(6):
        assert torch.equal(chunks[:, i, 0], logmel[..., 50 * i: 50 * (i + 1)])
    with pytest.raises(ValueError):
        split_chunks(logmel, 7)


def test_unknown_audio_mode_is_refused() -> None:
    with pytest.raises(ValueError):
        LogMel("phase")

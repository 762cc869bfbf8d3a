"""Log-mel audio features as MULSA computes them, and the §8 magnitude/frequency ablations.

torch.stft + an HTK mel filterbank (torchaudio's MelSpectrogram defaults: periodic Hann window,
centred frames with reflect padding, power 2, no filter normalisation), so torchaudio is not needed.
3 s at 16 kHz with hop 160 gives 301 centred frames; the first 300 are kept and split into 6 chunks of
50 frames, one audio token per visual frame.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import torch
from scipy.signal import resample_poly

RECORD_RATE = 44_100  # the rig's (and a contact mic's) recording rate
SAMPLE_RATE = 16_000
N_FFT = 400
HOP = 160
N_MELS = 64
FRAMES = 300
LOG_EPS = 1e-8


def to_policy_rate(pcm: np.ndarray) -> np.ndarray:
    """44.1 kHz → 16 kHz along the last axis, float32. A polyphase FIR (160/441) is local: resampling the
    last seconds of a stream gives the samples that resampling the whole episode gives (away from the
    cut), so the closed loop sees what training saw; an FFT resampler would wrap the episode's ends."""
    return resample_poly(np.asarray(pcm, dtype=np.float64), 160, 441, axis=-1).astype(np.float32)


def hz_to_mel(freq: torch.Tensor) -> torch.Tensor:
    return 2595.0 * torch.log10(1.0 + freq / 700.0)


def mel_to_hz(mel: torch.Tensor) -> torch.Tensor:
    return 700.0 * (10.0 ** (mel / 2595.0) - 1.0)


@functools.lru_cache(maxsize=8)  # built once per shape, not on every control step
def mel_filterbank(n_freqs: int, n_mels: int, sample_rate: int, f_min: float = 0.0,
                   f_max: float | None = None) -> torch.Tensor:
    """Triangular HTK mel filters, shape (n_freqs, n_mels); filter m peaks at the m+1-th mel point.
    The cached tensor is shared: do not modify it in place."""
    f_max = sample_rate / 2 if f_max is None else f_max
    freqs = torch.linspace(0, sample_rate / 2, n_freqs, dtype=torch.float64)
    mel_points = torch.linspace(hz_to_mel(torch.tensor(f_min, dtype=torch.float64)).item(),
                                hz_to_mel(torch.tensor(f_max, dtype=torch.float64)).item(), n_mels + 2,
                                dtype=torch.float64)
    hz_points = mel_to_hz(mel_points)
    widths = hz_points[1:] - hz_points[:-1]  # (n_mels + 1,)
    slopes = hz_points.unsqueeze(0) - freqs.unsqueeze(1)  # (n_freqs, n_mels + 2)
    rising = -slopes[:, :-2] / widths[:-1]
    falling = slopes[:, 2:] / widths[1:]
    return torch.clamp(torch.minimum(rising, falling), min=0.0).to(torch.float32)


def _full(mel: torch.Tensor) -> torch.Tensor:
    return mel


def _frequency_only(mel: torch.Tensor) -> torch.Tensor:
    # §8 "remove the information of audio magnitude": normalise each time window, keeping only the
    # relative scale among frequencies
    return mel / mel.sum(dim=-2, keepdim=True).clamp_min(1e-12)


def _magnitude_only(mel: torch.Tensor) -> torch.Tensor:
    # §8: sum the magnitude over all frequencies of a time window and give every bin that value, so the
    # spectrum is flat and only the loudness over time remains
    return mel.sum(dim=-2, keepdim=True).expand_as(mel).contiguous()


AUDIO_MODES: dict[str, Callable[[torch.Tensor], torch.Tensor]] = {
    "full": _full,
    "frequency": _frequency_only,
    "magnitude": _magnitude_only,
}


@dataclass(frozen=True)
class LogMel:
    """waveform (..., samples) at 16 kHz → log-mel (..., n_mels, frames)."""

    mode: str = "full"
    sample_rate: int = SAMPLE_RATE
    n_fft: int = N_FFT
    hop: int = HOP
    n_mels: int = N_MELS
    frames: int = FRAMES

    def __post_init__(self) -> None:
        if self.mode not in AUDIO_MODES:
            raise ValueError(f"unknown audio mode {self.mode!r}; expected one of {sorted(AUDIO_MODES)}")

    def __call__(self, waveform: torch.Tensor) -> torch.Tensor:
        waveform = torch.as_tensor(waveform, dtype=torch.float32)
        lead = waveform.shape[:-1]
        flat = waveform.reshape(-1, waveform.shape[-1])
        spec = torch.stft(flat, n_fft=self.n_fft, hop_length=self.hop, win_length=self.n_fft,
                          window=torch.hann_window(self.n_fft, device=flat.device), center=True,
                          pad_mode="reflect", return_complex=True).abs().pow(2)
        fbank = mel_filterbank(self.n_fft // 2 + 1, self.n_mels, self.sample_rate).to(flat.device)
        mel = torch.einsum("fm,bft->bmt", fbank, spec)[..., : self.frames]
        if mel.shape[-1] < self.frames:
            raise ValueError(f"audio too short: {mel.shape[-1]} frames, need {self.frames}")
        mel = AUDIO_MODES[self.mode](mel)
        return torch.log(mel + LOG_EPS).reshape(*lead, self.n_mels, self.frames)


def split_chunks(logmel: torch.Tensor, chunks: int) -> torch.Tensor:
    """(..., n_mels, frames) → (..., chunks, 1, n_mels, frames / chunks): one image per audio token."""
    frames = logmel.shape[-1]
    if frames % chunks:
        raise ValueError(f"{frames} frames do not split into {chunks} equal chunks")
    per = frames // chunks
    out = logmel.reshape(*logmel.shape[:-1], chunks, per).movedim(-2, -3)
    return out.unsqueeze(-3)

"""The audio ring buffer and windows out of it, resampled to the rate a consumer asks for."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
from scipy.signal import resample_poly


def to_float(pcm: np.ndarray) -> np.ndarray:
    """int16 or float32 PCM → float32 in [−1, 1]."""
    return pcm.astype(np.float32) / np.float32(32768) if pcm.dtype == np.int16 else pcm.astype(np.float32)


class AudioRing:
    """The last `seconds` of one microphone, float32 frames×channels. A rate or channel change restarts it."""

    def __init__(self, seconds: float) -> None:
        self.seconds = seconds
        self.sample_rate = 0
        self.channels = 0
        self._buf = np.zeros((0, 1), np.float32)
        self._end = 0  # write position
        self.total = 0  # frames ever written since the last restart
        self.end_time = 0.0  # stamp of the sample after the newest one

    @property
    def available(self) -> int:
        return min(self.total, len(self._buf))

    def write(self, pcm: np.ndarray, sample_rate: int, t_first: float) -> None:
        if sample_rate != self.sample_rate or pcm.shape[1] != self.channels:
            self.sample_rate, self.channels = sample_rate, pcm.shape[1]
            self._buf = np.zeros((max(1, int(np.ceil(self.seconds * sample_rate))), self.channels), np.float32)
            self._end = self.total = 0
        data = to_float(pcm)[-len(self._buf):]
        n, size = len(data), len(self._buf)
        first = min(n, size - self._end)
        self._buf[self._end:self._end + first] = data[:first]
        self._buf[:n - first] = data[first:]
        self._end = (self._end + n) % size
        self.total += len(pcm)
        self.end_time = t_first + len(pcm) / sample_rate

    def last(self, frames: int) -> np.ndarray:
        """The newest `frames` frames in time order (fewer if fewer are buffered)."""
        frames = min(frames, self.available)
        idx = (self._end - frames + np.arange(frames)) % len(self._buf)
        return self._buf[idx]

    def window(self, seconds: float, sample_rate: int) -> np.ndarray | None:
        """The last `seconds` at `sample_rate`: exactly round(seconds·rate) frames, or None if not buffered yet."""
        want = int(round(seconds * sample_rate))
        ratio = Fraction(sample_rate, self.sample_rate).limit_denominator(1000) if self.sample_rate else None
        if ratio is None:
            return None
        need = int(np.ceil(want * ratio.denominator / ratio.numerator))
        if need > self.available:
            return None
        # A little extra input on the old side keeps the filter's start-up transient out of the window.
        margin = min(self.available - need, int(0.01 * self.sample_rate))
        x = self.last(need + margin)
        if ratio != 1:
            x = resample_poly(x, ratio.numerator, ratio.denominator, axis=0).astype(np.float32)
        out = x[-want:]
        if len(out) < want:  # rounding of the polyphase length: pad the oldest end by edge repetition
            out = np.concatenate([np.repeat(out[:1], want - len(out), axis=0), out])
        return np.clip(out, -1.0, 1.0).astype(np.float32)

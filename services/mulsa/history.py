"""The closed loop's memory: one entry per control tick, turned into the same sample a dataset step gives.

`iter_samples` (services.mulsa.datasets.samples) slices a recorded episode; `EpisodeHistory.sample()`
builds the identical dict from what arrived so far (frames t−25 … t every 0.5 s padded with frame 0, the
episode's first tactile frame, the last 3 s of audio at 16 kHz, torques at the frame times), so the policy
sees in the loop what it saw in training. A unit test holds the two to the same arrays.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from services.mulsa.datasets.samples import history_indices, recent_audio

MICS = 2  # sample["audio"] rows: 0 gripper mic, 1 base/cup mic (PolicyConfig.mic picks one)


@dataclass
class Tick:
    """What the policy observed at one control tick."""

    table: np.ndarray  # H×W×3 uint8
    tactile: np.ndarray  # H×W×3 uint8
    torques: np.ndarray  # 7 float32
    pose: np.ndarray  # 6 float32
    wrist: np.ndarray | None = None


@dataclass
class EpisodeHistory:
    """Ticks and the raw audio of one microphone since the episode's first tick."""

    task: str
    mic: int = 1
    ticks: list[Tick] = field(default_factory=list)
    audio: list[np.ndarray] = field(default_factory=list)  # 44.1 kHz float32 blocks, one per tick

    def add(self, tick: Tick, audio_block: np.ndarray) -> None:
        """Append one tick and the audio of the control period that ended with it."""
        if self.ticks and tick.table.shape != self.ticks[0].table.shape:
            raise ValueError(f"table frame {tick.table.shape} differs from the episode's first "
                             f"{self.ticks[0].table.shape}")
        self.ticks.append(tick)
        block = np.asarray(audio_block, dtype=np.float32).reshape(-1)
        self.audio.append(block)

    def _audio16(self) -> np.ndarray:
        """(MICS, 48000): the policy's mic filled, the other zeros (the model reads one)."""
        raw = np.concatenate(self.audio) if self.audio else np.zeros(0, np.float32)
        out = np.zeros((MICS, 48000), np.float32)
        out[self.mic] = recent_audio(raw[None], raw.size)[0]
        return out

    def sample(self) -> dict[str, np.ndarray | int | str]:
        """The contract sample of the newest tick (as `iter_samples` yields it)."""
        if not self.ticks:
            raise ValueError("no tick yet")
        t = len(self.ticks) - 1
        idx = history_indices(t)
        ticks = [self.ticks[i] for i in idx]
        first = self.ticks[0]
        wrist = [k.wrist if k.wrist is not None else np.zeros_like(k.table) for k in ticks]
        return {
            "task": self.task, "episode": 0, "step": t,
            "table": np.stack([k.table for k in ticks]),
            "wrist": np.stack(wrist),
            "tactile": np.stack([k.tactile for k in ticks]),
            "tactile_first": first.tactile,
            "audio": self._audio16(),
            "torques": np.stack([k.torques for k in ticks]).astype(np.float32),
            "pose": self.ticks[t].pose.astype(np.float32),
            "action": -1,
        }

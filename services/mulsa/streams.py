"""The canonical sensor streams a MULSA policy reads, gathered into one observation per control tick.

A tick is due when a table-camera frame at least one control period (less a little slack) newer than the
last tick's arrives; it takes the newest tactile frame and joint torques and the audio that covers the
period up to the frame. With free-running sensors (a real rig) that samples the streams at the control
rate; with the lockstep task rig every frame is one control step.
"""

from __future__ import annotations

import asyncio
import time
from collections import deque
from dataclasses import dataclass

import numpy as np

from schemas.sensors import AudioChunk, RgbdFrame, TactileFrame, Wrench
from schemas.topics import AUDIO_CHUNK, CAMERA_RGBD, TACTILE_FRAME, WRENCH
from services.core import Node, RequestTimeout
from services.core.waiting import wait_event
from services.mulsa.history import Tick
from services.mulsa.settings import MulsaSettings

SLACK = 0.2  # share of a control period a frame may come early and still count as the next tick's
AUDIO_KEEP_S = 10.0


@dataclass
class Observation:
    t: float  # sensor time of the tick (the camera frame's stamp)
    tick: Tick
    audio: np.ndarray  # the period's samples of the policy's mic, 44.1 kHz float32


class SensorStreams:
    """Follows camera, tactile, audio and wrench; `next_tick` hands out one observation per tick."""

    def __init__(self, node: Node, settings: MulsaSettings, wants_wrist: bool, wants_torques: bool) -> None:
        self.settings = settings
        self.period = 1.0 / settings.control_hz
        self.wants_wrist, self.wants_torques = wants_wrist, wants_torques
        self.frame: RgbdFrame | None = None
        self.wrist: RgbdFrame | None = None
        self.tactile: TactileFrame | None = None
        self.wrench: Wrench | None = None
        self.audio: deque[AudioChunk] = deque()
        self.changed = asyncio.Event()
        self._subs = [
            (node.subscribe(CAMERA_RGBD, camera=settings.camera), "frame"),
            (node.subscribe(TACTILE_FRAME, sensor=settings.tactile), "tactile"),
            (node.subscribe(AUDIO_CHUNK, capacity=512, mic=settings.mic), "audio"),
            (node.subscribe(WRENCH, sensor=settings.wrench), "wrench"),
        ]
        if wants_wrist:
            self._subs.append((node.subscribe(CAMERA_RGBD, camera=settings.wrist_camera), "wrist"))

    async def follow(self) -> None:
        async with asyncio.TaskGroup() as group:
            for sub, slot in self._subs:
                group.create_task(self._pump(sub, slot))

    async def _pump(self, sub, slot: str) -> None:  # noqa: ANN001 - a Subscriber of that slot's model
        async for message in sub:
            if slot == "audio":
                if self.audio and message.stamp.t < self.audio[-1].stamp.t:
                    self.audio.clear()  # the sensor clock went back: a new episode on the rig
                self.audio.append(message)
                while self.audio and self.audio[-1].stamp.t - self.audio[0].stamp.t > AUDIO_KEEP_S:
                    self.audio.popleft()
            else:
                setattr(self, slot, message)
            self.changed.set()

    def _audio_between(self, start: float, end: float) -> tuple[np.ndarray, bool]:
        """Samples of the chunks that begin in [start, end), and whether the stream reached `end`."""
        eps = 0.25 * self.period
        blocks = [c.pcm[:, 0].astype(np.float32) / (32768.0 if c.pcm.dtype == np.int16 else 1.0)
                  for c in self.audio if start - eps <= c.stamp.t < end - eps]
        covered = any(c.stamp.t + c.pcm.shape[0] / c.sample_rate >= end - eps for c in self.audio)
        return (np.concatenate(blocks) if blocks else np.zeros(0, np.float32)), covered

    def _ready(self, after: float | None) -> bool:
        frame = self.frame
        if frame is None or (after is not None and frame.stamp.t < after + (1 - SLACK) * self.period):
            return False
        t = frame.stamp.t
        recent = t - 0.5 * self.period  # the other streams' newest message must belong to this tick
        if self.tactile is None or self.tactile.stamp.t < recent:
            return False
        if self.wants_torques and (self.wrench is None or self.wrench.joint_torques is None
                                   or self.wrench.stamp.t < recent):
            return False
        if self.wants_wrist and (self.wrist is None or self.wrist.stamp.t < recent):
            return False
        return self._audio_between(t - self.period, t)[1]

    async def next_tick(self, after: float | None) -> Observation:
        """Wait for the observation of the tick after sensor time `after` (None: the newest one now)."""
        deadline = time.monotonic() + self.settings.observation_timeout_s
        while not self._ready(after):
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                raise RequestTimeout(f"no complete observation (camera {self.settings.camera!r}, tactile "
                                     f"{self.settings.tactile!r}, mic {self.settings.mic!r}) within "
                                     f"{self.settings.observation_timeout_s:g} s")
            self.changed.clear()
            await wait_event(self.changed, remaining)
        frame = self.frame
        assert frame is not None and self.tactile is not None
        t = frame.stamp.t
        start = t - self.period if after is None else after
        audio, _ = self._audio_between(start, t)
        torques = (np.asarray(self.wrench.joint_torques, np.float32) if self.wrench is not None
                   and self.wrench.joint_torques is not None else np.zeros(7, np.float32))
        wrist = self.wrist.rgb if self.wants_wrist and self.wrist is not None else None
        tick = Tick(table=frame.rgb, tactile=self.tactile.image, torques=torques, pose=np.zeros(6, np.float32),
                    wrist=wrist)
        return Observation(t, tick, audio)

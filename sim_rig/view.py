"""`tactex rig view`: PNGs a person can look at — camera, depth, a tactile press strip, a spectrogram."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from sim_rig.audio.features import log_mel
from sim_rig.press import press, tap
from sim_rig.scene import Scene
from sim_rig.world import World


def _depth_image(depth: np.ndarray) -> np.ndarray:
    valid = depth > 0
    lo, hi = np.percentile(depth[valid], [1, 99]) if valid.any() else (0.0, 1.0)
    scaled = np.clip((depth - lo) / max(hi - lo, 1e-6), 0, 1)
    image = cv2.applyColorMap((255 * (1 - scaled)).astype(np.uint8), cv2.COLORMAP_TURBO)
    image[~valid] = 0
    return image


def _strip(reference: np.ndarray, frames: list[np.ndarray], depths: list[float], size: int = 256) -> np.ndarray:
    tiles = []
    for image, label in [(reference, "ref"), *zip(frames, [f"+{d:.2f} mm" for d in depths], strict=True)]:
        tile = cv2.cvtColor(cv2.resize(image, (size, size), interpolation=cv2.INTER_AREA), cv2.COLOR_RGB2BGR)
        cv2.putText(tile, label, (8, 24), cv2.FONT_HERSHEY_SIMPLEX, 0.6, (255, 255, 255), 1, cv2.LINE_AA)
        tiles.append(tile)
    return np.hstack(tiles)


def _spectrogram(audio: np.ndarray, sample_rate: int) -> np.ndarray:
    mel = log_mel(audio, sample_rate, n_fft=1024, hop=256, n_mels=96)  # mels × frames
    lo, hi = np.percentile(mel, [5, 99.5])
    scaled = np.clip((mel - lo) / max(hi - lo, 1e-6), 0, 1)[::-1]  # low frequencies at the bottom
    image = cv2.applyColorMap((255 * scaled).astype(np.uint8), cv2.COLORMAP_MAGMA)
    return cv2.resize(image, (max(image.shape[1] * 4, 512), 384), interpolation=cv2.INTER_NEAREST)


def spectrogram_image(audio: np.ndarray, sample_rate: int) -> np.ndarray:
    """A log-mel spectrogram as a BGR image (low frequencies at the bottom), e.g. for episode playback."""
    return _spectrogram(audio, sample_rate)


def write_views(scene: Scene, out: Path, target: str | None = None) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    world = World(scene)
    world.settle(0.5)
    rgb, depth = world.render_rgbd()
    written = [out / "camera.png", out / "depth.png"]
    cv2.imwrite(str(written[0]), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))
    cv2.imwrite(str(written[1]), _depth_image(depth))
    if world.tactile is not None and world.scene.objects:
        name = target or world.scene.objects[0].name
        result = press(world, name)
        written.append(out / f"tactile_press_{name}.png")
        cv2.imwrite(str(written[-1]), _strip(result.reference, result.frames, result.depths_mm))
        audio = tap(world, name)
        written.append(out / f"audio_tap_{name}.png")
        cv2.imwrite(str(written[-1]), _spectrogram(audio, world.audio.SAMPLE_RATE))
    world.close()
    return written

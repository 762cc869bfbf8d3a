"""Where each part of a MULSA demonstration dataset lives on disk: the LeRobotDataset v3 layout, with one
parquet file (and one audio file) per episode so that parallel workers and resumed runs never append to
a shared file. The templates below are also written to meta/info.json."""

from __future__ import annotations

from pathlib import Path

CODEBASE_VERSION = "v3.0"
CHUNK_SIZE = 1000  # episodes per chunk folder, as LeRobot's chunks_size
STREAMS = ("table", "wrist", "tactile")
RECORD_RATE = 44100  # audio is stored as recorded: 44.1 kHz, 4410 samples per 10 Hz control step

DATA_PATH = "data/chunk-{chunk_index:03d}/episode-{episode_index:06d}.parquet"
AUDIO_PATH = "audio/chunk-{chunk_index:03d}/episode-{episode_index:06d}.npy"
IMAGE_PATH = "images/{image_key}/episode-{episode_index:06d}/frame-{frame_index:06d}.png"
EPISODES_PATH = "meta/episodes/chunk-000/file-000.parquet"
TASKS_PATH = "meta/tasks.parquet"
INFO_PATH = "meta/info.json"


def chunk_of(episode: int) -> int:
    return episode // CHUNK_SIZE


def image_key(stream: str) -> str:
    return f"observation.images.{stream}"


def data_path(root: Path, episode: int) -> Path:
    return root / DATA_PATH.format(chunk_index=chunk_of(episode), episode_index=episode)


def audio_path(root: Path, episode: int) -> Path:
    return root / AUDIO_PATH.format(chunk_index=chunk_of(episode), episode_index=episode)


def image_dir(root: Path, stream: str, episode: int) -> Path:
    return (root / IMAGE_PATH.format(image_key=image_key(stream), episode_index=episode, frame_index=0)).parent


def frame_name(frame: int) -> str:
    return Path(IMAGE_PATH.format(image_key="", episode_index=0, frame_index=frame)).name

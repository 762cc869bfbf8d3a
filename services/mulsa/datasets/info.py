"""meta/info.json of a MULSA demonstration dataset in LeRobot v3 form: codebase version, fps, totals,
path templates and one feature entry (dtype, shape, names) per parquet column and image stream. Audio,
which LeRobot has no feature type for, is described under `audio` (an extra beside the features)."""

from __future__ import annotations

from pathlib import Path

import pyarrow.parquet as pq

from services.mulsa.datasets.columns import BY_NAME, feature
from services.mulsa.datasets.episodes import VAL_EVERY
from services.mulsa.datasets.layout import (
    AUDIO_PATH,
    CHUNK_SIZE,
    CODEBASE_VERSION,
    DATA_PATH,
    IMAGE_PATH,
    RECORD_RATE,
    STREAMS,
    chunk_of,
    data_path,
    image_key,
)

MICROPHONES = ("gripper", "base_or_cup")
BOOKKEEPING_DESCRIPTIONS = {
    "index": "frame index over the whole dataset",
    "episode_index": "episode number (meta/episodes)",
    "frame_index": "control step within the episode",
    "task_index": "row of meta/tasks.parquet",
}


def dataset_info(root: Path, metas: list[dict], task: str, sensors, num_actions: int) -> dict:
    h, w = sensors.image_hw
    th, tw = sensors.tactile_hw
    fps = int(sensors.control_hz) if float(sensors.control_hz).is_integer() else sensors.control_hz  # LeRobot: int
    schema = pq.read_schema(data_path(root, metas[0]["index"]))  # every episode file has the same columns
    features = {}
    for stream in STREAMS:
        features[image_key(stream)] = {"dtype": "image", "shape": [th, tw, 3] if stream == "tactile" else [h, w, 3],
                                       "names": ["height", "width", "channels"],
                                       "description": f"{stream} camera, RGB uint8 PNG per step"}
    for field in schema:
        entry = feature(BY_NAME.get(field.name), field.name, field)
        if field.name in BOOKKEEPING_DESCRIPTIONS:
            entry["description"] = BOOKKEEPING_DESCRIPTIONS[field.name]
        features[field.name] = entry
    features["action"]["num_classes"] = num_actions
    episodes = len(metas)
    return {
        "codebase_version": CODEBASE_VERSION,
        "robot_type": "franka_panda (simulated, sim_rig)",
        "task": task,
        "fps": fps,
        "total_episodes": episodes,
        "total_frames": sum(m["length"] for m in metas),
        "total_tasks": len({m["task"] for m in metas}),
        "chunks_size": CHUNK_SIZE,
        "total_chunks": chunk_of(max(m["index"] for m in metas)) + 1,
        "data_path": DATA_PATH,
        "image_path": IMAGE_PATH,
        "video_path": None,  # frames are PNG folders, not videos
        "audio_path": AUDIO_PATH,
        "splits": {"all": f"0:{episodes}"},
        "split_rule": f"meta/episodes `split`: every {VAL_EVERY}th episode of each variant is 'val', the rest"
                      " 'train' (interleaved, so not a LeRobot index range)",
        "features": features,
        "audio": {"dtype": "float32", "shape": "(channels, length·samples_per_step)", "sample_rate": RECORD_RATE,
                  "channels": list(MICROPHONES), "samples_per_step": round(RECORD_RATE / fps),
                  "description": "one npy per episode; samples [t·s, (t+1)·s) are the control period that ended at"
                                 " step t (LeRobot has no audio feature type, so this is an extra)"},
    }

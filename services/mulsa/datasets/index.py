"""The dataset-wide tables, (re)built from the per-episode parquet files after every run (fresh or
resumed): meta/tasks.parquet (the task instructions), meta/episodes/chunk-000/file-000.parquet (one
row per episode: LeRobot's bookkeeping columns plus our meta line), and the dataset-wide `index` and
`task_index` columns of each episode file, which depend on the episodes before it."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from services.mulsa.datasets.layout import EPISODES_PATH, TASKS_PATH, chunk_of, data_path
from services.mulsa.datasets.storage import read_episode_table, read_meta, write_table

# LeRobot's `tasks` are natural-language instructions; our meta line keeps the task key ("packing")
INSTRUCTIONS = {
    "packing": "insert the peg into the pocket of the base",
    "pouring": "pour 40 g of beads from the held cup into the cup on the scale",
}
EPISODE_BOOKKEEPING = ("episode_index", "tasks", "length", "dataset_from_index", "dataset_to_index",
                       "data/chunk_index", "data/file_index")


def instruction(task: str) -> str:
    try:
        return INSTRUCTIONS[task]
    except KeyError:
        raise KeyError(f"no instruction for MULSA task {task!r}; known: {sorted(INSTRUCTIONS)}") from None


def write_index(root: Path, episodes: list[int]) -> list[dict]:
    """Index EPISODES (all written) in this order; returns their meta lines."""
    metas = [read_meta(root, e) for e in episodes]
    tasks = list(dict.fromkeys(instruction(m["task"]) for m in metas))
    rows, start = [], 0
    for episode, meta in zip(episodes, metas, strict=True):
        text = instruction(meta["task"])
        _renumber(root, episode, start, tasks.index(text), meta)
        rows.append({"episode_index": episode, "tasks": [text], "length": meta["length"],
                     "dataset_from_index": start, "dataset_to_index": start + meta["length"],
                     "data/chunk_index": chunk_of(episode), "data/file_index": episode,
                     **{k: v for k, v in meta.items() if k not in ("index", "length")}})
        start += meta["length"]
    write_table(root / TASKS_PATH, pa.table({"task_index": pa.array(range(len(tasks)), pa.int64()),
                                             "task": tasks}))
    columns = dict.fromkeys(k for row in rows for k in row)  # union: a key missing from a row is null there
    write_table(root / EPISODES_PATH, pa.table({k: [row.get(k) for row in rows] for k in columns}))
    return metas


def _renumber(root: Path, episode: int, start: int, task_index: int, meta: dict) -> None:
    """Set the dataset-wide columns of one episode file (rewritten only when they changed)."""
    table = read_episode_table(root, episode)
    index = table.column("index").to_numpy()
    tasks = table.column("task_index").to_numpy()
    if len(index) and index[0] == start and (tasks == task_index).all():
        return
    table = table.set_column(table.schema.get_field_index("index"), "index",
                             pa.array(np.arange(start, start + len(index), dtype=np.int64)))
    table = table.set_column(table.schema.get_field_index("task_index"), "task_index",
                             pa.array(np.full(len(index), task_index, np.int64)))
    write_table(data_path(root, episode), table, meta)


def read_episodes(root: Path | str) -> list[dict]:
    """The meta line of every indexed episode (index, task, variant, seed, split, length, success, …)."""
    path = Path(root) / EPISODES_PATH
    if not path.is_file():
        raise FileNotFoundError(f"{path} is missing: not a MULSA dataset, or generation did not finish")
    out = []
    for row in pq.read_table(path).to_pylist():
        extra = {k: v for k, v in row.items() if k not in EPISODE_BOOKKEEPING and v is not None}
        out.append({"index": row["episode_index"], "length": row["length"], **extra})
    return out


def read_tasks(root: Path | str) -> list[str]:
    return pq.read_table(Path(root) / TASKS_PATH).column("task").to_pylist()

"""The per-step parquet table of an episode: which column holds which recorded array, what it means,
and the exact conversion both ways (so a read gives back the recorded arrays, dtypes included).

Vectors are fixed-size lists (LeRobot's `Sequence(length=n)`); scalars are plain columns."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pyarrow as pa

TRUTH_PREFIX = "truth_"  # privileged per-step state: stored under its own name, never a policy input


@dataclass(frozen=True)
class Column:
    key: str  # name in EpisodeRecord.table and in what read_table returns
    name: str  # parquet column = LeRobot feature name
    names: tuple[str, ...] | None  # what each vector entry is
    description: str


COLUMNS: tuple[Column, ...] = (
    Column("time_s", "timestamp", None, "seconds since the episode start (step / fps)"),
    Column("action", "action", None, "expert action label at t (services.mulsa.actions; packing 9·ix+3·iy+iz,"
           " pouring 3·ix+iφ)"),
    Column("pose", "observation.state", ("x", "y", "z", "roll", "pitch", "yaw"),
           "TCP position (m) and roll, pitch, yaw (rad) in the robot base frame"),
    Column("torques", "observation.torques", tuple(f"joint_{j}" for j in range(1, 8)),
           "joint torques (N·m) incl. gravity compensation"),
    Column("scale_g", "observation.scale_g", None, "scale reading, tared at the episode start (g)"),
    Column("shear_mm", "observation.shear_mm", ("x", "y"), "left-pad gel shear from the tangential load (mm)"),
    Column("success", "next.success", None, "true on the last step of a successful episode"),
)
BY_KEY = {c.key: c for c in COLUMNS}
BY_NAME = {c.name: c for c in COLUMNS}
# LeRobot's bookkeeping columns; index and task_index are dataset-wide and set when the index is built
BOOKKEEPING = ("index", "episode_index", "frame_index", "task_index")


def column_name(key: str) -> str:
    if key in BY_KEY:
        return BY_KEY[key].name
    if key.startswith(TRUTH_PREFIX):
        return key
    raise ValueError(f"no parquet column for table key {key!r}; known: {sorted(BY_KEY)} and {TRUTH_PREFIX}*")


def table_key(name: str) -> str:
    return BY_NAME[name].key if name in BY_NAME else name


def to_arrow(values: np.ndarray) -> pa.Array:
    if values.ndim == 1:
        return pa.array(values)
    if values.ndim == 2:
        return pa.FixedSizeListArray.from_arrays(pa.array(np.ascontiguousarray(values).reshape(-1)), values.shape[1])
    raise ValueError(f"a per-step column must be (T,) or (T, n), got shape {values.shape}")


def to_numpy(column: pa.ChunkedArray | pa.Array) -> np.ndarray:
    array = column.combine_chunks() if isinstance(column, pa.ChunkedArray) else column
    if pa.types.is_fixed_size_list(array.type):
        return array.flatten().to_numpy(zero_copy_only=False).reshape(len(array), array.type.list_size)
    return array.to_numpy(zero_copy_only=False)


def episode_table(episode: int, table: dict[str, np.ndarray], start: int = 0, task_index: int = 0) -> pa.Table:
    """One row per control step: the bookkeeping columns, then the recorded arrays."""
    steps = len(table["action"])
    frame = np.arange(steps, dtype=np.int64)
    columns = {"index": frame + start, "episode_index": np.full(steps, episode, np.int64), "frame_index": frame,
               "task_index": np.full(steps, task_index, np.int64)}
    arrays = {name: pa.array(v) for name, v in columns.items()}
    for key, values in table.items():
        if len(values) != steps:
            raise ValueError(f"table column {key!r} has {len(values)} rows, the episode has {steps} steps")
        arrays[column_name(key)] = to_arrow(np.asarray(values))
    return pa.table(arrays)


def recorded_arrays(table: pa.Table) -> dict[str, np.ndarray]:
    """The recorded arrays of an episode table under their EpisodeRecord.table keys."""
    return {table_key(name): to_numpy(table.column(name)) for name in table.column_names if name not in BOOKKEEPING}


def feature(column: Column | None, name: str, field: pa.Field) -> dict:
    """LeRobot info.json feature entry (dtype, shape, names) of one parquet column."""
    kind = field.type.value_type if pa.types.is_fixed_size_list(field.type) else field.type
    shape = [field.type.list_size] if pa.types.is_fixed_size_list(field.type) else [1]
    names = list(column.names) if column and column.names else None
    entry = {"dtype": np.dtype(kind.to_pandas_dtype()).name, "shape": shape, "names": names}
    if column:
        entry["description"] = column.description
    elif name.startswith(TRUTH_PREFIX):
        entry["description"] = "privileged per-step simulator state (never a policy input)"
    return entry

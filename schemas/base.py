"""Building blocks shared by every message: the base model, n-d array fields, stamps and frames."""

from __future__ import annotations

import time
from typing import Annotated, Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, GetCoreSchemaHandler, GetJsonSchemaHandler
from pydantic.json_schema import JsonSchemaValue
from pydantic_core import core_schema

KEY_CHUNK = r"^[A-Za-z0-9_\-.]+$"  # one Zenoh key chunk: no "/", no wildcards, not verbatim ("@")


class Message(BaseModel):
    """Base of every wire message: strict about unknown fields so typos fail loudly."""

    model_config = ConfigDict(extra="forbid", arbitrary_types_allowed=True, frozen=False)


# The codec serialises with `context={ARRAYS_CONTEXT: []}`: each array is appended there and the JSON
# header holds `{ARRAY_REF: index}` in its place; decoding hands the arrays back the same way.
ARRAYS_CONTEXT = "tactex.arrays"
ARRAY_REF = "$nd"


def _array_from_context(index: Any, context: Any) -> np.ndarray:
    arrays = context.get(ARRAYS_CONTEXT) if isinstance(context, dict) else None
    if arrays is None or not isinstance(index, int) or not 0 <= index < len(arrays):
        raise ValueError(f"array reference {index!r} has no array beside the header")
    return arrays[index]


class _NDArrayAnnotation:
    """Pydantic annotation for numpy arrays that travel as raw bytes (see `schemas.codec`).

    In Python the field holds an `np.ndarray`; in plain JSON (snapshots, logs, web clients) it is
    described by dtype and shape, because the bytes themselves never go through JSON.
    """

    def __init__(self, dtype: str | None = None, ndim: int | None = None) -> None:
        self.dtype = np.dtype(dtype) if dtype else None
        self.ndim = ndim

    def _validate(self, value: Any, info: core_schema.ValidationInfo) -> np.ndarray:
        if isinstance(value, dict) and ARRAY_REF in value:
            value = _array_from_context(value[ARRAY_REF], info.context)
        if not isinstance(value, np.ndarray):
            raise ValueError(f"expected a numpy array, got {type(value).__name__}")
        if self.dtype is not None and value.dtype != self.dtype:
            raise ValueError(f"expected dtype {self.dtype}, got {value.dtype}")
        if self.ndim is not None and value.ndim != self.ndim:
            raise ValueError(f"expected {self.ndim} dimensions, got shape {value.shape}")
        return value

    @staticmethod
    def _serialize(value: np.ndarray, info: core_schema.SerializationInfo) -> Any:
        arrays = info.context.get(ARRAYS_CONTEXT) if isinstance(info.context, dict) else None
        if arrays is None:
            return {"dtype": str(value.dtype), "shape": list(value.shape)}
        arrays.append(value)
        return {ARRAY_REF: len(arrays) - 1}

    def __get_pydantic_core_schema__(self, source: Any, handler: GetCoreSchemaHandler) -> core_schema.CoreSchema:
        return core_schema.with_info_plain_validator_function(
            self._validate,
            serialization=core_schema.plain_serializer_function_ser_schema(
                self._serialize, info_arg=True, when_used="json"
            ),
        )

    def __get_pydantic_json_schema__(
        self, schema: core_schema.CoreSchema, handler: GetJsonSchemaHandler
    ) -> JsonSchemaValue:
        return {
            "type": "object",
            "description": "n-d array carried as raw bytes beside the message header",
            "x-ndarray": {"dtype": str(self.dtype) if self.dtype else "any", "ndim": self.ndim or "any"},
        }


def NDArray(dtype: str | None = None, ndim: int | None = None) -> Any:  # noqa: N802 - reads as a type
    """`NDArray("uint8", 3)` is a field type for an H×W×3 uint8 image, and so on."""
    return Annotated[np.ndarray, _NDArrayAnnotation(dtype, ndim)]


def now_s() -> float:
    return time.time()


class Stamp(Message):
    """When and where a measurement was taken; `frame_id` names the coordinate frame."""

    t: float = Field(default_factory=now_s, description="seconds since the Unix epoch (sim time on the rig)")
    seq: int = Field(0, ge=0, description="per-publisher sequence number")
    frame_id: str = ""


class Vector3(Message):
    x: float = 0.0
    y: float = 0.0
    z: float = 0.0


class Quaternion(Message):
    """Unit quaternion, scalar first (w, x, y, z), as MuJoCo stores it."""

    w: float = 1.0
    x: float = 0.0
    y: float = 0.0
    z: float = 0.0


class Pose(Message):
    """A rigid transform; metres and a unit quaternion."""

    position: Vector3 = Field(default_factory=Vector3)
    orientation: Quaternion = Field(default_factory=Quaternion)


class Transform(Message):
    """`parent_T_child` as a 4×4 homogeneous matrix, row-major, metres."""

    parent: str
    child: str
    matrix: list[list[float]] = Field(
        default_factory=lambda: np.eye(4).tolist(), min_length=4, max_length=4, description="4×4, row-major"
    )
    residual_rotation_deg: float | None = None
    residual_translation_mm: float | None = None

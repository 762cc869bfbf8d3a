"""Wire codec: a small JSON header beside raw array bytes.

Layout of one payload (little-endian):

    b"TXM1" | u32 meta_len | meta JSON | u32 body_len | body JSON | padding to 16 | array bytes ...

`meta` names the model (`s`) and lists each array as `[dtype, shape, offset]` (offset from the start of
the array section, each array aligned to 16 bytes). `body` is the model's JSON with `{"$nd": i}` in
place of array i. Decoding reads arrays with `np.frombuffer` straight out of the payload (no copy), so
decoded arrays are read-only views; copy one before writing to it.
"""

from __future__ import annotations

import json
import struct
from typing import TypeVar

import numpy as np
from pydantic import BaseModel, ValidationError

from schemas.base import ARRAYS_CONTEXT

MAGIC = b"TXM1"
_U32 = struct.Struct("<I")
_ALIGN = 16

M = TypeVar("M", bound=BaseModel)


class DecodeError(ValueError):
    """The payload is not a valid encoding of the expected model."""


def _pad(n: int) -> int:
    return (-n) % _ALIGN


def encode(message: BaseModel) -> bytearray:
    arrays: list[np.ndarray] = []
    body = message.__pydantic_serializer__.to_json(message, context={ARRAYS_CONTEXT: arrays})
    table = []
    offset = 0
    flat = []
    for array in arrays:
        contiguous = np.ascontiguousarray(array)
        table.append([contiguous.dtype.str, list(contiguous.shape), offset])
        flat.append((offset, contiguous))
        offset += contiguous.nbytes + _pad(contiguous.nbytes)
    meta = json.dumps({"s": type(message).__name__, "a": table}, separators=(",", ":")).encode()
    head_len = 4 + 4 + len(meta) + 4 + len(body)
    start = head_len + _pad(head_len)
    buf = bytearray(start + offset)
    buf[0:4] = MAGIC
    _U32.pack_into(buf, 4, len(meta))
    buf[8 : 8 + len(meta)] = meta
    pos = 8 + len(meta)
    _U32.pack_into(buf, pos, len(body))
    buf[pos + 4 : pos + 4 + len(body)] = body
    view = memoryview(buf)
    for off, array in flat:
        view[start + off : start + off + array.nbytes] = array.reshape(-1).view(np.uint8).data
    return buf


def decode(payload: bytes | bytearray | memoryview, model: type[M]) -> M:
    data = memoryview(payload)
    try:
        if bytes(data[:4]) != MAGIC:
            raise DecodeError("not a tactex message (bad magic)")
        (meta_len,) = _U32.unpack_from(data, 4)
        meta = json.loads(bytes(data[8 : 8 + meta_len]))
        pos = 8 + meta_len
        (body_len,) = _U32.unpack_from(data, pos)
        body = data[pos + 4 : pos + 4 + body_len]
        if len(body) != body_len:
            raise DecodeError("truncated header")
        head_len = pos + 4 + body_len
        start = head_len + _pad(head_len)
        arrays = []
        for dtype_str, shape, offset in meta["a"]:
            dtype = np.dtype(dtype_str)
            count = int(np.prod(shape)) if shape else 1
            if start + offset + count * dtype.itemsize > len(data):
                raise DecodeError("truncated array section")
            arrays.append(np.frombuffer(data, dtype=dtype, count=count, offset=start + offset).reshape(shape))
    except DecodeError:
        raise
    except (struct.error, ValueError, KeyError, TypeError) as exc:
        raise DecodeError(f"malformed payload: {exc}") from exc
    if meta.get("s") != model.__name__:
        raise DecodeError(f"expected a {model.__name__}, got a {meta.get('s')!r}")
    try:
        return model.model_validate_json(bytes(body), context={ARRAYS_CONTEXT: arrays})
    except ValidationError as exc:
        raise DecodeError(f"invalid {model.__name__}: {exc}") from exc


def schema_name(payload: bytes | bytearray | memoryview) -> str | None:
    """The model name a payload claims to carry, or None if it is not a tactex message."""
    try:
        data = memoryview(payload)
        if bytes(data[:4]) != MAGIC:
            return None
        (meta_len,) = _U32.unpack_from(data, 4)
        return json.loads(bytes(data[8 : 8 + meta_len])).get("s")
    except (struct.error, ValueError):
        return None

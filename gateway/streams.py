"""Turning bus messages into WebSocket frames: images as JPEG bytes, everything else as JSON."""

from __future__ import annotations

import re

import cv2
import numpy as np
from pydantic import BaseModel

from schemas.base import KEY_CHUNK
from schemas.topics import TOPICS, Delivery, Topic


class UnknownStream(LookupError):
    pass


def streamable_topics() -> dict[str, Topic]:
    """Every latest-wins topic can be watched live, except privileged rig truth (DESIGN §4: evaluation
    and tests only); commands and events have their own routes."""
    return {name: t for name, t in TOPICS.items()
            if t.delivery is Delivery.LATEST_WINS and "/truth/" not in t.template}


def resolve(stream: str, params: dict[str, str]) -> tuple[Topic, dict[str, str]]:
    topic = streamable_topics().get(stream)
    if topic is None:
        raise UnknownStream(f"unknown stream {stream!r}; streams: {sorted(streamable_topics())}")
    unknown = set(params) - set(topic.params)
    if unknown:
        raise UnknownStream(f"{stream} takes {topic.params}, not {sorted(unknown)}")
    bad = {k: v for k, v in params.items() if not re.match(KEY_CHUNK, v)}
    if bad:  # also refuses "*": one socket relays one stream
        raise UnknownStream(f"{bad} must be single names (letters, digits, _ - .)")
    return topic, params


def image_field(message: BaseModel) -> np.ndarray | None:
    """The message's colour image (the first H×W×3 uint8 array field), if it has one."""
    for name in type(message).model_fields:
        value = getattr(message, name)
        if isinstance(value, np.ndarray) and value.dtype == np.uint8 and value.ndim == 3 and value.shape[2] == 3:
            return value
    return None


def to_jpeg(rgb: np.ndarray, quality: int) -> bytes:
    ok, buf = cv2.imencode(".jpg", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, quality])
    if not ok:
        raise ValueError("JPEG encoding failed")
    return buf.tobytes()

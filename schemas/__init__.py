"""The wire contract: message models, the topic/query registry, and the codec.

Every message the platform carries is a pydantic model here; every key is declared once in
`schemas.topics`. Snapshots of each model's JSON schema live in `schemas/snapshots/` and are
regenerated with `tactex schemas dump`.
"""

from schemas import analysis, arm, base, errors, hardness, health, jobs, perception, rig, sensors, topics
from schemas.codec import DecodeError, decode, encode

__all__ = [
    "DecodeError",
    "analysis",
    "arm",
    "base",
    "decode",
    "encode",
    "errors",
    "hardness",
    "health",
    "jobs",
    "perception",
    "rig",
    "sensors",
    "topics",
]

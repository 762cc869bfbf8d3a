"""The one registry of every key the platform uses: topics (pub/sub) and queries (request/reply).

A key template is `tactex/{robot}/...` with named `{placeholders}`; `key(robot=..., **params)` fills it,
and any placeholder left out becomes `*` so the same entry serves subscriptions over many instances.
No service writes a key string by hand.
"""

from __future__ import annotations

import re
import string
from dataclasses import dataclass
from enum import StrEnum
from typing import Generic, TypeVar

from pydantic import BaseModel

from schemas.analysis import AnalysisAnswer, AnalysisPlan, AnalysisRequest, AnswerRequest
from schemas.arm import ArmCommandRequest, ArmResult, ArmState, EStop
from schemas.base import KEY_CHUNK, Transform
from schemas.hardness import HardnessRequest, HardnessResult
from schemas.health import HealthQuery, ServiceHealth
from schemas.jobs import JobEvent, JobList, JobListQuery, JobQuery, JobStatus, JobSubmitted
from schemas.mulsa import PolicyStart, PolicyStatus, PolicyStep, PolicyStop, TaskInfo, TaskReset, TaskState
from schemas.perception import ContactState, Detections, DetectRequest, ReferenceSet, SetReference
from schemas.rig import (
    RigArmMove,
    RigArmMoveResult,
    RigArmStop,
    RigClock,
    SceneInfo,
    SceneList,
    SceneListQuery,
    SceneLoad,
    SceneReset,
    Truth,
    TruthMasks,
    TruthMasksQuery,
    TruthQuery,
)
from schemas.sensors import (
    AudioChunk,
    AudioWindowRequest,
    DepthFilterRequest,
    ExtrinsicsUpdate,
    RgbdFrame,
    ScaleReading,
    TactileFrame,
    Wrench,
)

T = TypeVar("T", bound=BaseModel)
Req = TypeVar("Req", bound=BaseModel)
Rep = TypeVar("Rep", bound=BaseModel)

_CHUNK = re.compile(KEY_CHUNK)


class Delivery(StrEnum):
    LATEST_WINS = "latest-wins"  # sensor streams: drop the oldest, never block a publisher
    NEVER_DROP = "never-drop"  # commands, events, results: reliable, back-pressure instead of loss


def _fields(template: str) -> list[str]:
    return [name for _, name, _, _ in string.Formatter().parse(template) if name]


def fill(template: str, robot: str | None, params: dict[str, str]) -> str:
    """Fill a key template; missing placeholders become `*`. Values must be single key chunks."""
    values = {"robot": robot if robot is not None else "*", **params}
    for name, value in values.items():
        if value != "*" and not _CHUNK.match(str(value)):
            raise ValueError(f"{name}={value!r} is not a valid key chunk (letters, digits, _ - .)")
    unknown = set(params) - set(_fields(template))
    if unknown:
        raise ValueError(f"{template} has no placeholder(s) {sorted(unknown)}")
    return template.format(**{name: values.get(name, "*") for name in _fields(template)})


@dataclass(frozen=True)
class Topic(Generic[T]):
    name: str
    template: str
    model: type[T]
    delivery: Delivery
    doc: str

    def key(self, robot: str | None = None, **params: str) -> str:
        return fill(self.template, robot, params)

    @property
    def params(self) -> list[str]:
        return [p for p in _fields(self.template) if p != "robot"]


@dataclass(frozen=True)
class Query(Generic[Req, Rep]):
    name: str
    template: str
    request: type[Req]
    reply: type[Rep]
    doc: str
    timeout_s: float = 2.0  # default for callers; every call has one

    def key(self, robot: str | None = None, **params: str) -> str:
        return fill(self.template, robot, params)

    @property
    def params(self) -> list[str]:
        return [p for p in _fields(self.template) if p != "robot"]


L, N = Delivery.LATEST_WINS, Delivery.NEVER_DROP

# --- topics ------------------------------------------------------------------------------------------
CAMERA_RGBD = Topic("camera.rgbd", "tactex/{robot}/sensors/camera/{camera}/rgbd", RgbdFrame, L,
                    "colour + aligned depth, intrinsics and extrinsics")
TACTILE_FRAME = Topic("tactile.frame", "tactex/{robot}/sensors/tactile/{sensor}/frame", TactileFrame, L,
                      "GelSight image (+ marker centroids)")
AUDIO_CHUNK = Topic("audio.chunk", "tactex/{robot}/sensors/audio/{mic}/chunk", AudioChunk, L,
                    "contact-microphone PCM block")
SCALE_READING = Topic("scale.reading", "tactex/{robot}/sensors/scale/{scale}/reading", ScaleReading, L,
                      "weight in grams")
WRENCH = Topic("wrench", "tactex/{robot}/sensors/wrench/{sensor}", Wrench, L,
               "6-D wrist wrench and joint torques")
ARM_STATE = Topic("arm.state", "tactex/{robot}/arm/{arm}/state", ArmState, L, "joints, TCP pose, flags")
ARM_ESTOP = Topic("arm.estop", "tactex/{robot}/arm/{arm}/estop", EStop, N,
                  "halt motion within one control tick")
CONTACT_STATE = Topic("tactile.contact", "tactex/{robot}/tactile/{sensor}/contact", ContactState, L,
                      "contact / no contact at the sensor frame rate")
DETECTIONS = Topic("segmentation.detections", "tactex/{robot}/segmentation/{camera}/detections", Detections, L,
                   "latest detections, for display")
JOB_EVENTS = Topic("jobs.events", "tactex/{robot}/orchestrator/jobs/{job}/events", JobEvent, N,
                   "progress of one job, seq without gaps")

MULSA_STEP = Topic("mulsa.step", "tactex/{robot}/mulsa/step", PolicyStep, N,
                   "one closed-loop decision per control tick, with per-modality attention")
MULSA_STATUS = Topic("mulsa.status", "tactex/{robot}/mulsa/status", PolicyStatus, N,
                     "the policy service's episode state, on every change")

# rig device streams (the sim backends of services/sensors and services/arm read these)
RIG_CAMERA = Topic("rig.camera", "tactex/{robot}/rig/camera/{camera}/rgbd", RgbdFrame, L, "rendered RGB-D")
RIG_TACTILE = Topic("rig.tactile", "tactex/{robot}/rig/tactile/{sensor}/frame", TactileFrame, L, "simulated GelSight")
RIG_AUDIO = Topic("rig.audio", "tactex/{robot}/rig/audio/{mic}/chunk", AudioChunk, L, "simulated contact mic")
RIG_WRENCH = Topic("rig.wrench", "tactex/{robot}/rig/wrench/{sensor}", Wrench, L, "simulated wrist wrench")
RIG_ARM_STATE = Topic("rig.arm.state", "tactex/{robot}/rig/arm/{arm}/state", ArmState, L, "simulated arm")
RIG_SCALE = Topic("rig.scale", "tactex/{robot}/rig/scale/{scale}/reading", ScaleReading, L, "simulated scale")
RIG_CLOCK = Topic("rig.clock", "tactex/{robot}/rig/clock", RigClock, L, "simulated time")
RIG_TRUTH = Topic("rig.truth", "tactex/{robot}/rig/truth/objects", Truth, L,
                  "privileged: object poses, labels, hardness (evaluation and tests only)")
RIG_TASK_STATE = Topic("rig.task.state", "tactex/{robot}/rig/truth/task", TaskState, N,
                        "privileged: the MULSA episode after each control step (evaluation only)")

# --- queries -----------------------------------------------------------------------------------------
HEALTH = Query("health", "tactex/{robot}/health/{service}/{instance}", HealthQuery, ServiceHealth,
               "every service instance answers", timeout_s=1.0)
DEPTH_FILTERED = Query("sensors.depth_filtered", "tactex/{robot}/sensors/camera/{camera}/filtered",
                       DepthFilterRequest, RgbdFrame, "per-pixel median depth over the last N frames", 5.0)
AUDIO_WINDOW = Query("sensors.audio_window", "tactex/{robot}/sensors/audio/{mic}/window", AudioWindowRequest,
                     AudioChunk, "the last seconds of a microphone, resampled")
SET_EXTRINSICS = Query("sensors.set_extrinsics", "tactex/{robot}/sensors/camera/{camera}/extrinsics",
                       ExtrinsicsUpdate, Transform, "store a calibrated base_T_camera")
TACTILE_REFERENCE = Query("tactile.reference", "tactex/{robot}/tactile/{sensor}/reference", SetReference,
                          ReferenceSet, "take the next frame as the contact reference", timeout_s=3.0)
ARM_COMMAND = Query("arm.command", "tactex/{robot}/arm/{arm}/command", ArmCommandRequest, ArmResult,
                    "move-to, probe, delta step, home, stop", timeout_s=60.0)
DETECT = Query("segmentation.detect", "tactex/{robot}/segmentation/detect", DetectRequest, Detections,
               "find objects and their 3-D centroids", timeout_s=10.0)
HARDNESS = Query("tactile.hardness", "tactex/{robot}/tactile/hardness", HardnessRequest, HardnessResult,
                 "press sequence → Shore 00", timeout_s=10.0)
LLM_PARSE = Query("llm.parse", "tactex/{robot}/llm/parse", AnalysisRequest, AnalysisPlan,
                  "text → plan", timeout_s=10.0)
LLM_ANSWER = Query("llm.answer", "tactex/{robot}/llm/answer", AnswerRequest, AnalysisAnswer,
                   "facts → one paragraph", timeout_s=30.0)
JOB_SUBMIT = Query("jobs.submit", "tactex/{robot}/orchestrator/jobs/submit", AnalysisRequest, JobSubmitted,
                   "queue an analysis job")
JOB_GET = Query("jobs.get", "tactex/{robot}/orchestrator/jobs/get", JobQuery, JobStatus, "one job's status")
JOB_CANCEL = Query("jobs.cancel", "tactex/{robot}/orchestrator/jobs/cancel", JobQuery, JobStatus,
                   "cancel a queued or running job")
JOB_LIST = Query("jobs.list", "tactex/{robot}/orchestrator/jobs/list", JobListQuery, JobList, "recent jobs")

RIG_SCENE_LOAD = Query("rig.scene.load", "tactex/{robot}/rig/scene/load", SceneLoad, SceneInfo,
                       "load a shipped, written or generated scene", timeout_s=30.0)
RIG_SCENE_RESET = Query("rig.scene.reset", "tactex/{robot}/rig/scene/reset", SceneReset, SceneInfo,
                        "back to the scene's start", timeout_s=30.0)
RIG_SCENE_LIST = Query("rig.scene.list", "tactex/{robot}/rig/scene/list", SceneListQuery, SceneList,
                       "shipped scene names")
RIG_ARM_MOVE = Query("rig.arm.move", "tactex/{robot}/rig/arm/{arm}/move", RigArmMove, RigArmMoveResult,
                     "move the simulated arm; answers when the move ends", timeout_s=60.0)
RIG_ARM_STOP = Query("rig.arm.stop", "tactex/{robot}/rig/arm/{arm}/stop", RigArmStop, RigArmMoveResult,
                     "hold the simulated arm where it is", timeout_s=2.0)
RIG_TRUTH_GET = Query("rig.truth.get", "tactex/{robot}/rig/truth/get", TruthQuery, Truth,
                      "privileged truth now (evaluation and tests only)")
RIG_TRUTH_MASKS = Query("rig.truth.masks", "tactex/{robot}/rig/truth/masks", TruthMasksQuery, TruthMasks,
                        "privileged: exact object masks of a rig camera (evaluation, tests, oracle only)", 5.0)

RIG_TASK_RESET = Query("rig.task.reset", "tactex/{robot}/rig/task/reset", TaskReset, TaskInfo,
                       "task rig: start a MULSA episode (variant, seed)", timeout_s=60.0)
MULSA_START = Query("mulsa.start", "tactex/{robot}/mulsa/start", PolicyStart, PolicyStatus,
                    "run the loaded policy closed loop", timeout_s=10.0)
MULSA_STOP = Query("mulsa.stop", "tactex/{robot}/mulsa/stop", PolicyStop, PolicyStatus,
                   "stop the running episode", timeout_s=10.0)

# Liveliness tokens live under a verbatim `@alive` chunk: `tactex/**` does not match them (DESIGN §7).
ALIVE_TEMPLATE = "tactex/{robot}/@alive/{service}/{instance}"

TOPICS: dict[str, Topic] = {t.name: t for t in globals().values() if isinstance(t, Topic)}
QUERIES: dict[str, Query] = {q.name: q for q in globals().values() if isinstance(q, Query)}


def alive_key(robot: str | None = None, service: str = "*", instance: str = "*") -> str:
    return fill(ALIVE_TEMPLATE, robot, {"service": service, "instance": instance})


def parse_alive_key(key: str) -> tuple[str, str, str]:
    """`tactex/rig0/@alive/gateway/ab12` → ("rig0", "gateway", "ab12")."""
    parts = key.split("/")
    if len(parts) != 5 or parts[0] != "tactex" or parts[2] != "@alive":
        raise ValueError(f"not a liveliness key: {key}")
    return parts[1], parts[3], parts[4]

"""The sim backend: the rig's device streams (`tactex/<robot>/rig/**`) republished as canonical messages."""

from __future__ import annotations

from collections.abc import AsyncIterator

from pydantic import BaseModel, Field
from pydantic_settings import BaseSettings, SettingsConfigDict

from schemas.base import KEY_CHUNK
from schemas.topics import RIG_AUDIO, RIG_CAMERA, RIG_SCALE, RIG_TACTILE, RIG_WRENCH, Topic
from services.sensors.backends import register
from services.sensors.backends.base import DeviceUnavailable, Driver


class SimConfig(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="TACTEX_SENSORS_SIM_", extra="ignore")

    rig_robot: str | None = Field(None, pattern=KEY_CHUNK, description="the rig's robot id; default: this robot's")
    audio_capacity: int = Field(512, ge=1, description="rig audio blocks queued: audio is a stream, not a snapshot")


class SimDriver(Driver):
    """Subscribes to one rig device stream; the rig names its devices as the canonical ones by default."""

    rig_topic: Topic
    rig_param: str  # the rig topic's placeholder for the device

    def connect(self) -> None:
        if self.node is None:
            raise DeviceUnavailable("the sim backend needs a bus node to reach the rig")
        capacity = self.config.audio_capacity if self.kind == "audio" else None
        self._sub = self.node.subscribe(self.rig_topic, capacity=capacity, robot=self.config.rig_robot,
                                        **{self.rig_param: self.device})

    async def frames(self) -> AsyncIterator[BaseModel]:
        async for message in self._sub:
            yield message

    def close(self) -> None:
        if getattr(self, "_sub", None) is not None and self.node is not None:
            self.node.release(self._sub)
            self._sub = None


@register("camera", "sim", SimConfig)
class SimCamera(SimDriver):
    rig_topic, rig_param = RIG_CAMERA, "camera"


@register("tactile", "sim", SimConfig)
class SimTactile(SimDriver):
    rig_topic, rig_param = RIG_TACTILE, "sensor"


@register("audio", "sim", SimConfig)
class SimMicrophone(SimDriver):
    rig_topic, rig_param = RIG_AUDIO, "mic"


@register("scale", "sim", SimConfig)
class SimScale(SimDriver):
    rig_topic, rig_param = RIG_SCALE, "scale"


@register("wrench", "sim", SimConfig)
class SimWrench(SimDriver):
    rig_topic, rig_param = RIG_WRENCH, "sensor"

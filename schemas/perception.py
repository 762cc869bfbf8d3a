"""What segmentation and contact detection produce."""

from __future__ import annotations

from pydantic import Field

from schemas.base import Message, NDArray, Stamp, Vector3


class Detection(Message):
    label: str
    score: float = Field(ge=0.0, le=1.0)
    mask: NDArray("bool", 2) = Field(description="H×W instance mask in the camera image")
    box_xyxy: tuple[float, float, float, float] = Field(description="pixels")
    centroid_px: tuple[float, float] = Field(description="(u, v) pixels")
    centroid_camera: Vector3 | None = Field(None, description="metres, camera frame")
    centroid_base: Vector3 | None = Field(None, description="metres, robot base frame")
    top_base: Vector3 | None = Field(None, description="metres, robot base frame: the highest visible part, where"
                                     " the probe presses (the centroid lies on the side the camera sees)")
    place_base: Vector3 | None = Field(None, description="metres, robot base frame: where the object is, as the "
                                       "answer says it: the top, or the middle of a long object's visible extent")


class DetectRequest(Message):
    """Find these labels (all produce when empty) in the latest frame of `camera`."""

    labels: list[str] = Field(default_factory=list)
    camera: str = "table"


class Detections(Message):
    stamp: Stamp
    camera: str
    detections: list[Detection]
    model_id: str


class ContactState(Message):
    """Contact rule of TactEx: SSIM against the reference ≤ threshold AND marker displacement ≥ threshold."""

    stamp: Stamp
    sensor: str
    in_contact: bool
    ssim: float
    marker_displacement_px: float


class SetReference(Message):
    """Take a frame of the sensor as the no-contact reference that contact is judged against."""

    sensor: str = "gelsight"
    after_t: float | None = Field(None, description="the first frame stamped at or after this robot time, the "
                                  "newest one already received included (a probe names the frame it took at "
                                  "hover); unset: the next frame to arrive")


class ReferenceSet(Message):
    stamp: Stamp
    sensor: str
    markers: int = Field(ge=0, description="markers detected in the reference")

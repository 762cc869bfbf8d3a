"""The tactile service's HARDNESS query over a real Zenoh session, with the shipped model."""

from __future__ import annotations

import math

import numpy as np
import pytest

from schemas.arm import PressFrame, PressSequence
from schemas.base import Pose, Stamp
from schemas.hardness import HardnessRequest
from schemas.sensors import TactileFrame
from schemas.topics import HARDNESS
from services.core import BadRequest, Node, NotFound
from services.tactile.hardness.predictor import HardnessPredictor
from services.tactile.press_folder import find_presses
from tests.conftest import Bus, wait_alive
from tests.services.tactile.test_metrics import DATA, needs_data

pytestmark = pytest.mark.slow


def press_of(reference: np.ndarray, frames: np.ndarray) -> PressSequence:
    def frame(image: np.ndarray, seq: int, depth: float) -> PressFrame:
        return PressFrame(frame=TactileFrame(stamp=Stamp(seq=seq), sensor="gelsight", image=image), tcp=Pose(),
                          depth_mm=depth)

    return PressSequence(sensor="gelsight", reference=frame(reference, 0, 0.0),
                         frames=[frame(f, i + 1, 0.25 * i) for i, f in enumerate(frames)], contact_pose=Pose(),
                         duration_s=1.0)


@pytest.fixture
async def tactile(bus: Bus, node: Node) -> None:
    bus.spawn("-m", "services.tactile", env={"TACTEX_TACTILE_MC_SAMPLES": "8"})
    await wait_alive(node, "tactile", timeout=90)  # torch and the model load before it counts as alive


@needs_data
async def test_hardness_of_real_frames_matches_the_shipped_model_in_process(tactile: None, node: Node) -> None:
    reference, frames = find_presses(DATA)[0].load()
    got = await node.call(HARDNESS, HardnessRequest(press=press_of(reference, frames)))
    predictor = HardnessPredictor.default()
    expected, _ = predictor.predict(reference, frames, samples=8)
    assert got.model_id == predictor.model_id
    assert math.isfinite(got.shore00) and 0 <= got.shore00 <= 100 and got.uncertainty >= 0
    assert got.shore00 == pytest.approx(expected, abs=1e-3)  # the dropout-free value: the same model
    assert got.inference_ms > 0


async def test_wrong_presses_get_typed_errors(tactile: None, node: Node) -> None:
    image = np.full((256, 256, 3), 128, np.uint8)
    with pytest.raises(BadRequest, match="8"):  # seven contact frames: the model takes eight
        await node.call(HARDNESS, HardnessRequest(press=press_of(image, np.stack([image] * 7))))
    with pytest.raises(BadRequest, match="differ in size"):
        await node.call(HARDNESS, HardnessRequest(press=press_of(image[:200], np.stack([image] * 8))))
    with pytest.raises(NotFound, match="not loaded"):
        await node.call(HARDNESS, HardnessRequest(press=press_of(image, np.stack([image] * 8)), model_id="nope"))
    tiny = np.full((16, 16, 3), 128, np.uint8)  # smaller than any model's input
    with pytest.raises(BadRequest):
        await node.call(HARDNESS, HardnessRequest(press=press_of(tiny, np.stack([tiny] * 8))))

"""The tactile service over a real Zenoh session: reference on request, contact state per frame."""

from __future__ import annotations

import asyncio

import cv2
import numpy as np
import pytest

from schemas.base import Stamp
from schemas.perception import SetReference
from schemas.sensors import TactileFrame
from schemas.topics import CONTACT_STATE, TACTILE_FRAME, TACTILE_REFERENCE
from services.core import BadRequest, Node, RequestTimeout
from tests.conftest import Bus, wait_alive
from tests.services.tactile.test_metrics import DATA, _recorded_rows, needs_data

pytestmark = pytest.mark.slow


def rgb(name: str) -> np.ndarray:
    return cv2.cvtColor(cv2.imread(str(DATA / name), cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB)


@pytest.fixture
async def tactile(bus: Bus, node: Node) -> None:
    bus.spawn("-m", "services.tactile", env={"TACTEX_TACTILE_REFERENCE_TIMEOUT_S": "1.0"})
    await wait_alive(node, "tactile", timeout=90)  # the hardness model loads before it counts as alive


@needs_data
async def test_contact_state_follows_the_reference_and_matches_the_recorded_values(tactile: None,
                                                                                    node: Node) -> None:
    frames = node.publisher(TACTILE_FRAME, sensor="gelsight")
    states = node.subscribe(CONTACT_STATE, sensor="gelsight", capacity=16)

    async def publish(image: np.ndarray, seq: int) -> None:
        frames.put(TactileFrame(stamp=Stamp(seq=seq), sensor="gelsight", image=image))

    reference = asyncio.create_task(node.call(TACTILE_REFERENCE, SetReference(sensor="gelsight")))
    await asyncio.sleep(0.2)
    await publish(rgb("lime_0_Ref_0.png"), 0)
    done = await reference
    assert done.markers >= 50
    row = next(r for r in _recorded_rows() if r["Object"] == "lime" and r["Contact"] == "5")
    await publish(rgb("lime_0_Contact5_0.png"), 1)
    state = await asyncio.wait_for(states.recv(), 10)
    assert state.in_contact and state.stamp.seq == 1
    assert state.ssim == pytest.approx(float(row["SSIM"]), abs=1e-9)
    assert state.marker_displacement_px == pytest.approx(float(row["Marker_Displacement"]), abs=1e-9)
    await publish(rgb("lime_0_Ref_0.png"), 2)  # the reference itself: no contact
    state = await asyncio.wait_for(states.recv(), 10)
    assert not state.in_contact and state.ssim == pytest.approx(1.0)


async def test_reference_requests_fail_clearly(tactile: None, node: Node) -> None:
    with pytest.raises(RequestTimeout, match="no frame from gelsight"):
        await node.call(TACTILE_REFERENCE, SetReference(sensor="gelsight"))
    with pytest.raises(BadRequest, match="serves 'gelsight'"):
        await node.call(TACTILE_REFERENCE, SetReference(sensor="finger"), sensor="gelsight")

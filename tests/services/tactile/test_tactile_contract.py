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
from sim_rig.tactile import GelSightSim, default_config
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


async def test_a_reference_named_by_time_uses_a_frame_already_received_or_waits_for_one(tactile: None,
                                                                                         node: Node) -> None:
    """`after_t` names the frame a probe took at hover: held already, it is the reference at once; not yet
    sent, the first frame stamped at or after it is (earlier ones are judged against the old reference)."""
    frames = node.publisher(TACTILE_FRAME, sensor="gelsight")
    states = node.subscribe(CONTACT_STATE, sensor="gelsight", capacity=16)
    image = GelSightSim(default_config()).reference()
    frames.put(TactileFrame(stamp=Stamp(t=1.0, seq=1), sensor="gelsight", image=image))
    await asyncio.sleep(0.5)  # the service has it
    held = await node.call(TACTILE_REFERENCE, SetReference(sensor="gelsight", after_t=1.0))
    assert held.stamp.t == 1.0 and held.markers > 0

    later = asyncio.create_task(node.call(TACTILE_REFERENCE, SetReference(sensor="gelsight", after_t=2.0)))
    await asyncio.sleep(0.3)
    frames.put(TactileFrame(stamp=Stamp(t=1.5, seq=2), sensor="gelsight", image=image))
    judged = await asyncio.wait_for(states.recv(), 10)  # too early for the reference: judged against t = 1
    assert judged.stamp.t == 1.5 and not later.done()
    frames.put(TactileFrame(stamp=Stamp(t=2.0, seq=3), sensor="gelsight", image=image))
    assert (await asyncio.wait_for(later, 10)).stamp.t == 2.0


async def test_a_reference_request_given_up_on_does_not_set_the_reference_later(tactile: None, node: Node) -> None:
    frames = node.publisher(TACTILE_FRAME, sensor="gelsight")
    states = node.subscribe(CONTACT_STATE, sensor="gelsight", capacity=16)
    image = GelSightSim(default_config()).reference()
    frames.put(TactileFrame(stamp=Stamp(t=1.0, seq=1), sensor="gelsight", image=image))
    await asyncio.sleep(0.5)
    await node.call(TACTILE_REFERENCE, SetReference(sensor="gelsight", after_t=1.0))
    with pytest.raises(RequestTimeout):  # the fixture's reference timeout is 1 s
        await node.call(TACTILE_REFERENCE, SetReference(sensor="gelsight", after_t=5.0))
    frames.put(TactileFrame(stamp=Stamp(t=5.0, seq=2), sensor="gelsight", image=image))
    judged = await asyncio.wait_for(states.recv(), 10)  # judged against t = 1, not taken as a reference
    assert judged.stamp.t == 5.0

"""The probe's descent over real Zenoh against the rig: an object far taller than where the probe was aimed
stops the transit-speed part of the descent, and the probe fails with a typed error, backed off to hover; one a
little taller is touched on the first search step, and the search starts again from higher up."""

from __future__ import annotations

import asyncio

import pytest

from schemas.arm import Probe
from schemas.base import Vector3
from schemas.rig import SceneLoad, TruthObject, TruthQuery
from schemas.topics import ARM_STATE, RIG_SCENE_LOAD, RIG_TRUTH_GET
from services.core import Conflict, Node
from tests.conftest import Bus
from tests.services.arm.test_arm_contract import SCENE, command, start

pytestmark = pytest.mark.slow


async def _hard_cube(bus: Bus, node: Node) -> TruthObject:
    """The platform on the cubes scene; the Shore 95 cube, as the rig has it (the test's privilege)."""
    await start(bus, node, "reference_cubes", touch=True)
    await node.call(RIG_SCENE_LOAD, SceneLoad(text=SCENE))
    await asyncio.sleep(0.5)
    truth = await node.call(RIG_TRUTH_GET, TruthQuery())
    return next(o for o in truth.objects if o.shore00 > 90)


async def test_an_object_far_above_the_aim_stops_the_fast_descent(bus: Bus, node: Node) -> None:
    cube = await _hard_cube(bus, node)
    c = cube.pose.position
    top = c.z + 0.015
    aim = top - 0.040  # 40 mm too low: the transit-speed part ends 15 mm inside the cube
    with pytest.raises(Conflict, match="over the limit 2 N") as failed:  # the search's contact force, not 30 N
        await command(node, Probe(target=Vector3(x=c.x, y=c.y, z=aim), search_above_m=0.005))
    print(failed.value.message)
    states = node.subscribe(ARM_STATE, arm="main")
    state = await asyncio.wait_for(states.recv(), 5)
    assert state.tcp.position.z == pytest.approx(aim + 0.08, abs=0.002)  # backed off to hover
    after = await node.call(RIG_TRUTH_GET, TruthQuery())
    moved = next(o for o in after.objects if o.name == cube.name).pose.position
    assert abs(moved.x - c.x) < 0.002 and abs(moved.y - c.y) < 0.002  # touched, not knocked away


async def test_contact_on_the_first_search_step_searches_again_from_higher_up(bus: Bus, node: Node) -> None:
    c = (await _hard_cube(bus, node)).pose.position
    top = c.z + 0.015
    fair = (await command(node, Probe(target=Vector3(x=c.x, y=c.y, z=top), search_above_m=0.002))).press
    low = (await command(node, Probe(target=Vector3(x=c.x, y=c.y, z=top - 0.004), search_above_m=0.002))).press
    # Aimed 4 mm low, the search starts 2 mm inside the cube: it backs off 5 mm and finds the same contact as
    # when aimed right (a 1 mm staircase from a different start: within one step), not 2 mm in.
    assert low.contact_pose.position.z == pytest.approx(fair.contact_pose.position.z, abs=0.0011)
    # Without the second search it would have ended ~3 steps (~0.75 s) sooner than the fair one; with it, later:
    # by 0.12-1.08 s in six runs (a staircase from another start may take a step more or fewer, and in fast mode
    # each wall-clock hop's simulated time varies with the load).
    assert low.duration_s > fair.duration_s, (low.duration_s, fair.duration_s)

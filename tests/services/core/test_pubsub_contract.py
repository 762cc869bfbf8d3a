"""Pub/sub across processes, per delivery policy, over a real router."""

from __future__ import annotations

import asyncio

import pytest
import zenoh

from schemas.sensors import ScaleReading
from schemas.topics import JOB_EVENTS, SCALE_READING
from services.core import Node
from services.core.bridge import SubscriberOverrun
from tests.conftest import Bus, wait_alive


async def test_never_drop_delivers_everything_in_order_to_a_slow_consumer(bus: Bus, node: Node) -> None:
    n = 3000
    events = node.subscribe(JOB_EVENTS, job="flood")
    bus.spawn("-m", "tests.helpers.bus_peer", "publish-events", str(n))
    seqs = []
    while len(seqs) < n:
        event = await asyncio.wait_for(events.recv(), 20)
        seqs.append(event.seq)
        if len(seqs) < 200:
            await asyncio.sleep(0.002)  # fall behind: the backlog waits in the queue, nothing is lost
    assert seqs == list(range(n))
    assert events.dropped == 0 and events.lost == 0


async def test_a_stalled_never_drop_consumer_overruns_loudly_and_blocks_nothing_else(
        bus: Bus, node: Node) -> None:
    events = node.subscribe(JOB_EVENTS, job="flood", capacity=8)
    bus.spawn("-m", "tests.helpers.bus_peer", "publish-events", "500")
    while events.received < 500:  # the consumer does not read at all meanwhile
        await asyncio.sleep(0.05)
    # The session is not frozen by the full queue: other traffic on the same node goes on.
    assert await node.alive("peer-publish-events")
    seqs = [(await events.recv()).seq for _ in range(8)]
    assert seqs == list(range(8))
    with pytest.raises(SubscriberOverrun) as overrun:
        await events.recv()
    assert overrun.value.lost == 492 == events.lost


async def test_latest_wins_keeps_the_newest_for_a_slow_consumer(bus: Bus, node: Node) -> None:
    readings = node.subscribe(SCALE_READING, scale="table", capacity=1)
    bus.spawn("-m", "tests.helpers.bus_peer", "publish-scale", "200", "400")
    first = await asyncio.wait_for(readings.recv(), 20)
    assert isinstance(first, ScaleReading)
    while readings.received < 150:  # not reading: the publisher goes on, the queue keeps replacing
        await asyncio.sleep(0.05)
    newest = await asyncio.wait_for(readings.recv(), 5)
    assert newest.stamp.seq >= 149 and readings.dropped >= 148


async def test_wildcard_subscription_reports_the_concrete_key(bus: Bus, node: Node) -> None:
    readings = node.subscribe(SCALE_READING)  # every scale on this robot
    bus.spawn("-m", "tests.helpers.bus_peer", "publish-scale", "50", "100")
    received = await asyncio.wait_for(readings.recv_received(), 20)
    assert received.key == SCALE_READING.key(bus.robot, scale="table")


def _put_raw(bus: Bus, key: str, *payloads: bytes) -> None:
    """Payloads straight onto the bus from a bare Zenoh session, past the typed publishers."""
    raw = zenoh.open(zenoh.Config.from_json5(bus.settings().zenoh_config_json()))
    try:
        for payload in payloads:
            raw.put(key, payload)
    finally:
        raw.close()


async def test_malformed_payload_is_dropped_and_the_subscriber_lives_on(bus: Bus, node: Node) -> None:
    readings = node.subscribe(SCALE_READING, scale="table", capacity=16)
    await asyncio.sleep(0.2)
    _put_raw(bus, SCALE_READING.key(bus.robot, scale="table"),
             b"not a message at all", b"TXM1\xff\xff\xff\xff")  # the second: right magic, impossible header
    bus.spawn("-m", "tests.helpers.bus_peer", "publish-scale", "5", "50")
    reading = await asyncio.wait_for(readings.recv(), 20)
    assert isinstance(reading, ScaleReading)
    assert readings.malformed == 2


async def test_arrivals_report_every_message_by_key_without_decoding_it(bus: Bus, node: Node) -> None:
    watched = node.subscribe(SCALE_READING, scale="table", capacity=16)
    await asyncio.sleep(0.2)
    key = SCALE_READING.key(bus.robot, scale="table")
    _put_raw(bus, key, b"not a message at all")  # arrives all the same: a watcher asks when, not what
    arrivals = watched.arrivals()
    assert await asyncio.wait_for(anext(arrivals), 20) == key
    assert watched.malformed == 0


async def test_publisher_refuses_wildcards_and_wrong_types(node: Node) -> None:
    with pytest.raises(ValueError, match="wildcard"):
        node.publisher(SCALE_READING)
    pub = node.publisher(SCALE_READING, scale="table")
    with pytest.raises(TypeError, match="ScaleReading"):
        pub.put(object())  # type: ignore[arg-type]


async def test_liveliness_appears_and_disappears_with_the_process(bus: Bus, node: Node) -> None:
    from tests.conftest import wait_gone

    proc = bus.spawn("-m", "tests.helpers.bus_peer", "idle")
    await wait_alive(node, "peer-idle")
    proc.kill()  # no clean shutdown: the router must notice the lost session
    await wait_gone(node, "peer-idle")

"""Request/reply across processes: replies, typed errors, timeouts, no responder."""

from __future__ import annotations

import time

import pytest
import zenoh

from schemas.codec import decode
from schemas.errors import ErrorReply
from schemas.jobs import JobQuery, JobStatus
from schemas.topics import JOB_GET, JOB_SUBMIT
from services.core import BadRequest, InternalError, Node, NotFound, RequestTimeout, ServiceUnavailable
from tests.conftest import Bus, wait_alive


@pytest.fixture
async def responder(bus: Bus, node: Node) -> None:
    bus.spawn("-m", "tests.helpers.bus_peer", "responder")
    await wait_alive(node, "peer-responder")


async def test_reply_is_typed(responder: None, node: Node) -> None:
    job = await node.call(JOB_GET, JobQuery(job_id="abc"))
    assert isinstance(job, JobStatus) and job.job_id == "abc"


async def test_handler_error_arrives_as_the_same_class(responder: None, node: Node) -> None:
    with pytest.raises(NotFound, match="no job missing") as info:
        await node.call(JOB_GET, JobQuery(job_id="missing"))
    assert info.value.service == "peer-responder"


async def test_handler_bug_is_an_internal_error_not_a_hang(responder: None, node: Node) -> None:
    with pytest.raises(InternalError, match="handler bug"):
        await node.call(JOB_GET, JobQuery(job_id="crash"))


async def test_slow_handler_times_out(responder: None, node: Node) -> None:
    started = time.monotonic()
    with pytest.raises(RequestTimeout):
        await node.call(JOB_GET, JobQuery(job_id="slow"), timeout=0.3)
    assert time.monotonic() - started < 1.0


async def test_nobody_serving_is_unavailable(node: Node) -> None:
    with pytest.raises(ServiceUnavailable, match="jobs.submit"):
        from schemas.analysis import AnalysisRequest

        await node.call(JOB_SUBMIT, AnalysisRequest(text="hello"), timeout=1.0)


async def test_undecodable_request_gets_a_bad_request_reply(responder: None, bus: Bus) -> None:
    raw = zenoh.open(zenoh.Config.from_json5(bus.settings().zenoh_config_json()))
    try:
        replies = list(raw.get(JOB_GET.key(bus.robot), payload=b"garbage", timeout=2.0))
    finally:
        raw.close()
    assert len(replies) == 1 and replies[0].err is not None
    error = decode(replies[0].err.payload.to_bytes(), ErrorReply)
    assert error.code == "bad_request"
    assert BadRequest.code == error.code


async def test_call_checks_the_request_type(node: Node) -> None:
    with pytest.raises(TypeError, match="JobQuery"):
        await node.call(JOB_GET, JobStatus)  # type: ignore[arg-type]

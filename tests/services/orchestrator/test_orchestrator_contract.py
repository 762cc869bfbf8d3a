"""The orchestrator over a real Zenoh session: its queries, job events, cancellation, restarts."""

from __future__ import annotations

import asyncio
import signal
from pathlib import Path

import pytest

from schemas.analysis import AnalysisRequest
from schemas.jobs import JobEvent, JobListQuery, JobQuery, JobStatus
from schemas.topics import JOB_CANCEL, JOB_EVENTS, JOB_GET, JOB_LIST, JOB_SUBMIT
from services.core import Conflict, Node, NotFound
from tests.conftest import Bus, wait_alive, wait_gone

pytestmark = pytest.mark.slow


def start_orchestrator(bus: Bus, store: Path):  # noqa: ANN201
    return bus.spawn("-m", "services.orchestrator", env={"TACTEX_ORCHESTRATOR_STORE_PATH": str(store)})


async def start_with_stuck_pipeline(bus: Bus, node: Node, store: Path):  # noqa: ANN201
    """The orchestrator with every service its pipeline needs, the llm one never answering: jobs stay running."""
    for name in ("segmentation", "arm", "tactile"):
        bus.spawn("-m", "tests.helpers.bus_peer", "idle", name)
    bus.spawn("-m", "tests.helpers.bus_peer", "slow-llm")
    orchestrator = start_orchestrator(bus, store)
    for name in ("orchestrator", "llm", "segmentation", "arm", "tactile"):
        await wait_alive(node, name)
    return orchestrator


async def wait_state(node: Node, job_id: str, *states: str, timeout: float = 10.0) -> JobStatus:
    deadline = asyncio.get_running_loop().time() + timeout
    while True:
        job = await node.call(JOB_GET, JobQuery(job_id=job_id))
        if job.state in states:
            return job
        if asyncio.get_running_loop().time() > deadline:
            raise TimeoutError(f"job {job_id} is {job.state}, not {states}")
        await asyncio.sleep(0.05)


async def test_job_without_its_services_fails_with_a_typed_error_and_gapless_events(
        bus: Bus, node: Node, tmp_path: Path) -> None:
    start_orchestrator(bus, tmp_path / "jobs.sqlite3")
    await wait_alive(node, "orchestrator")
    events = node.subscribe(JOB_EVENTS, capacity=64)  # every job of this robot
    submitted = await node.call(JOB_SUBMIT, AnalysisRequest(text="how hard is the lime?"))
    job = await wait_state(node, submitted.job_id, "failed")
    assert job.error.code == "unavailable"
    assert "llm" in job.error.message and "arm" in job.error.message
    seen: list[JobEvent] = []
    while not seen or seen[-1].state != "failed":
        seen.append(await asyncio.wait_for(events.recv(), 5))
    assert [e.seq for e in seen] == list(range(len(seen)))
    assert seen[-1].seq == job.last_event_seq
    listed = await node.call(JOB_LIST, JobListQuery())
    assert [j.job_id for j in listed.jobs] == [submitted.job_id]


async def test_unknown_job_is_not_found(bus: Bus, node: Node, tmp_path: Path) -> None:
    start_orchestrator(bus, tmp_path / "jobs.sqlite3")
    await wait_alive(node, "orchestrator")
    with pytest.raises(NotFound):
        await node.call(JOB_GET, JobQuery(job_id="nope"))


async def test_running_job_is_cancelled_and_queued_jobs_survive_a_crash(
        bus: Bus, node: Node, tmp_path: Path) -> None:
    store = tmp_path / "jobs.sqlite3"
    orchestrator = await start_with_stuck_pipeline(bus, node, store)

    first = await node.call(JOB_SUBMIT, AnalysisRequest(text="which banana is ripest?"))
    second = await node.call(JOB_SUBMIT, AnalysisRequest(text="how hard is the lime?"))
    running = await wait_state(node, first.job_id, "running")
    assert (await node.call(JOB_GET, JobQuery(job_id=second.job_id))).state == "queued"
    while running.stage != "parse":  # stuck in the slow llm
        running = await wait_state(node, first.job_id, "running")

    # The orchestrator dies mid-job. Restarted on the same store, the running job is failed as
    # interrupted and the queued one is picked up again.
    orchestrator.send_signal(signal.SIGKILL)
    orchestrator.wait()
    await wait_gone(node, "orchestrator")
    start_orchestrator(bus, store)
    await wait_alive(node, "orchestrator")
    interrupted = await wait_state(node, first.job_id, "failed")
    assert interrupted.error.code == "interrupted"
    resumed = await wait_state(node, second.job_id, "running")
    assert resumed.job_id == second.job_id

    cancelling = await node.call(JOB_CANCEL, JobQuery(job_id=second.job_id))
    assert cancelling.job_id == second.job_id
    cancelled = await wait_state(node, second.job_id, "cancelled")
    assert cancelled.state == "cancelled"
    with pytest.raises(Conflict, match="already cancelled"):
        await node.call(JOB_CANCEL, JobQuery(job_id=second.job_id))


async def test_cancel_at_any_moment_ends_the_job_and_a_stop_leaves_it_interrupted(
        bus: Bus, node: Node, tmp_path: Path) -> None:
    store = tmp_path / "jobs.sqlite3"
    orchestrator = await start_with_stuck_pipeline(bus, node, store)

    # Cancel right after submitting, while the runner takes the job: it must end cancelled,
    # never stay queued.
    for _ in range(10):
        submitted = await node.call(JOB_SUBMIT, AnalysisRequest(text="how hard is the lime?"))
        try:
            await node.call(JOB_CANCEL, JobQuery(job_id=submitted.job_id))
        except Conflict:
            pass  # it had already ended
        assert (await wait_state(node, submitted.job_id, "cancelled")).state == "cancelled"

    running = await node.call(JOB_SUBMIT, AnalysisRequest(text="which banana is ripest?"))
    await wait_state(node, running.job_id, "running")
    orchestrator.send_signal(signal.SIGTERM)  # a clean stop mid-job: not a user's cancel
    assert orchestrator.wait(timeout=5) == 0
    start_orchestrator(bus, store)
    await wait_alive(node, "orchestrator")
    job = await wait_state(node, running.job_id, "failed")
    assert job.error.code == "interrupted"

"""Jobs: `POST /analyze`, `GET /jobs`, `GET /jobs/{id}`, `POST /jobs/{id}/cancel`, `WS /ws/jobs/{id}`."""

from __future__ import annotations

import asyncio
from typing import Annotated

from fastapi import APIRouter, Query, Response, WebSocket, WebSocketDisconnect, status

from gateway.deps import MonitorDep, NodeDep, WsNodeDep
from gateway.ws import reject, until_disconnect
from schemas.analysis import AnalysisRequest
from schemas.jobs import TERMINAL_STATES, JobList, JobListQuery, JobQuery, JobStatus, JobSubmitted
from schemas.topics import JOB_CANCEL, JOB_EVENTS, JOB_GET, JOB_LIST, JOB_SUBMIT
from services.core import RequestTimeout, ServiceError, ServiceUnavailable
from services.core.bridge import SubscriberOverrun
from services.core.waiting import within

router = APIRouter(tags=["jobs"])


@router.post("/analyze", status_code=status.HTTP_202_ACCEPTED, response_model=JobSubmitted | JobStatus,
             responses={200: {"model": JobStatus, "description": "`wait=true`: the finished job"},
                        503: {"description": "no orchestrator is running"},
                        504: {"description": "`wait=true` and the job did not end within `timeout_s`"}})
async def analyze(request: AnalysisRequest, node: NodeDep, monitor: MonitorDep, response: Response,
                  wait: Annotated[bool, Query(description="block until the job ends and return it")] = False,
                  timeout_s: Annotated[float, Query(gt=0, le=3600)] = 600.0) -> JobSubmitted | JobStatus:
    """Queue an analysis; follow it at `GET /jobs/{id}` or `WS /ws/jobs/{id}`, or pass `wait=true`."""
    if not monitor.alive("orchestrator"):
        raise ServiceUnavailable("no orchestrator is running: start it with `tactex up` "
                                 "(or `python -m services.orchestrator`)", service="gateway")
    submitted = await node.call(JOB_SUBMIT, request)
    response.headers["Location"] = f"/jobs/{submitted.job_id}"
    if not wait:
        return submitted
    job = await _until_done(node, submitted.job_id, timeout_s)
    response.status_code = status.HTTP_200_OK
    return job


async def _until_done(node: NodeDep, job_id: str, timeout_s: float) -> JobStatus:
    """The job once it is terminal: woken by its events, re-read from the orchestrator (the record)."""
    events = node.subscribe(JOB_EVENTS, job=job_id)
    deadline = asyncio.get_running_loop().time() + timeout_s
    try:
        while True:
            job = await node.call(JOB_GET, JobQuery(job_id=job_id))
            if job.state in TERMINAL_STATES:
                return job
            left = deadline - asyncio.get_running_loop().time()
            if left <= 0:
                raise RequestTimeout(f"job {job_id} is still {job.state} after {timeout_s:g} s; follow it at "
                                     f"/jobs/{job_id}", service="gateway", details={"job_id": job_id})
            try:  # an event, or a re-read every second in case one was missed
                await within(events.recv(), min(left, 1.0))
            except (TimeoutError, SubscriberOverrun):
                pass
    finally:
        events.close()


@router.get("/jobs", response_model=JobList)
async def list_jobs(node: NodeDep, limit: Annotated[int, Query(ge=1, le=1000)] = 50) -> JobList:
    """The newest jobs first."""
    return await node.call(JOB_LIST, JobListQuery(limit=limit))


@router.get("/jobs/{job_id}", response_model=JobStatus, responses={404: {"description": "no such job"}})
async def get_job(job_id: str, node: NodeDep) -> JobStatus:
    return await node.call(JOB_GET, JobQuery(job_id=job_id))


@router.post("/jobs/{job_id}/cancel", response_model=JobStatus)
async def cancel_job(job_id: str, node: NodeDep) -> JobStatus:
    return await node.call(JOB_CANCEL, JobQuery(job_id=job_id))


@router.websocket("/ws/jobs/{job_id}")
async def job_events(websocket: WebSocket, job_id: str, node: WsNodeDep) -> None:
    """Sends `{"type": "status", ...}` first, then `{"type": "event", ...}` per event until the job ends.

    Subscribing before reading the status means no event falls between the two.
    """
    try:
        query = JobQuery(job_id=job_id)
    except ValueError as exc:
        await reject(websocket, "bad_request", f"not a job id: {exc}")
        return
    await websocket.accept()
    events = node.subscribe(JOB_EVENTS, job=query.job_id)

    async def relay() -> None:
        try:
            job = await node.call(JOB_GET, query)
        except ServiceError as exc:
            await reject(websocket, exc.code, str(exc))
            return
        await websocket.send_text('{"type":"status","job":' + job.model_dump_json() + "}")
        last_seq, state = job.last_event_seq, job.state
        while state not in TERMINAL_STATES:
            try:
                event = await events.recv()
            except SubscriberOverrun as exc:  # fell behind: the client re-reads the status
                await reject(websocket, "conflict", str(exc))
                return
            if event is None:
                break
            if event.seq <= last_seq:
                continue
            last_seq, state = event.seq, event.state
            await websocket.send_text('{"type":"event","event":' + event.model_dump_json() + "}")
        await websocket.close()

    try:
        await until_disconnect(websocket, relay())
    except WebSocketDisconnect:
        pass
    finally:
        node.release(events)

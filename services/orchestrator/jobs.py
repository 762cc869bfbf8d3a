"""Jobs: a queue (one job owns the arm at a time), cancellation, persisted status and events."""

from __future__ import annotations

import asyncio
import logging
import uuid
from collections.abc import Awaitable, Callable

from schemas.analysis import AnalysisAnswer, AnalysisRequest
from schemas.jobs import (
    TERMINAL_STATES,
    JobError,
    JobEvent,
    JobList,
    JobListQuery,
    JobQuery,
    JobStatus,
    JobSubmitted,
)
from schemas.topics import JOB_EVENTS
from services.core import Conflict, Node, NotFound, ServiceError
from services.orchestrator.pipeline import Report
from services.orchestrator.store import JobStore, utcnow

log = logging.getLogger(__name__)

Pipeline = Callable[[AnalysisRequest, Report], Awaitable[AnalysisAnswer]]


class JobRunner:
    def __init__(self, node: Node, store: JobStore, pipeline: Pipeline, max_queued: int) -> None:
        self.node, self.store, self.pipeline, self.max_queued = node, store, pipeline, max_queued
        self._queue: asyncio.Queue[str] = asyncio.Queue()
        self._running: tuple[str, asyncio.Task] | None = None
        self._recover()

    def _recover(self) -> None:
        """After a restart: a job that was running lost its robot state, so it fails; queued ones resume."""
        for job in self.store.in_state("running"):
            self._emit(job, state="failed", message="the orchestrator restarted while this job ran",
                       error=JobError(code="interrupted", message="orchestrator restarted mid-job"))
        for job in self.store.in_state("queued"):
            self._queue.put_nowait(job.job_id)

    # --- request handlers ----------------------------------------------------------------------------
    async def submit(self, request: AnalysisRequest) -> JobSubmitted:
        if self.store.count_active() >= self.max_queued:
            raise Conflict(f"{self.max_queued} jobs are already waiting; try again later")
        now = utcnow()
        job = JobStatus(job_id=uuid.uuid4().hex[:12], state="queued", request=request, created_at=now,
                        updated_at=now)
        self._emit(job, state="queued", message="job queued")
        self._queue.put_nowait(job.job_id)
        return JobSubmitted(job_id=job.job_id, state="queued")

    async def get(self, query: JobQuery) -> JobStatus:
        job = self.store.get(query.job_id)
        if job is None:
            raise NotFound(f"no job {query.job_id}")
        return job

    async def cancel(self, query: JobQuery) -> JobStatus:
        job = await self.get(query)
        if job.state in TERMINAL_STATES:
            raise Conflict(f"job {job.job_id} already {job.state}")
        if self._running and self._running[0] == job.job_id:
            self._running[1].cancel()
            return job  # the runner records the cancellation when the pipeline unwinds
        return self._emit(job, state="cancelled", message="cancelled before it started")

    async def list(self, query: JobListQuery) -> JobList:
        return JobList(jobs=self.store.recent(query.limit))

    # --- the runner ----------------------------------------------------------------------------------
    async def run_forever(self) -> None:
        while True:
            job = self.store.get(await self._queue.get())
            if job is None or job.state != "queued":
                continue  # cancelled while waiting
            task = asyncio.create_task(self._run(job))
            self._running = (job.job_id, task)
            try:
                await asyncio.shield(task)
            except asyncio.CancelledError:
                if not task.done():  # the service is stopping, not the job being cancelled
                    task.cancel()
                    raise
            finally:
                self._running = None

    async def _run(self, job: JobStatus) -> None:
        job = self._emit(job, state="running", message="started")

        async def report(stage: str, progress: float, message: str) -> None:
            nonlocal job
            job = self._emit(job, stage=stage, progress=progress, message=message)

        try:
            answer = await self.pipeline(job.request, report)
        except asyncio.CancelledError:
            self._emit(job, state="cancelled", message="cancelled")
        except ServiceError as exc:
            self._emit(job, state="failed", message=str(exc), error=JobError(code=exc.code, message=str(exc)))
        except Exception as exc:
            log.exception("pipeline crashed", extra={"job_id": job.job_id})
            self._emit(job, state="failed", message=str(exc), error=JobError(code="internal", message=str(exc)))
        else:
            self._emit(job, state="succeeded", progress=1.0, message="done", answer=answer,
                       data={"answer": answer.text})

    def _emit(self, job: JobStatus, *, message: str, data: dict | None = None, **changes: object) -> JobStatus:
        """Apply a change, persist it with its event, then publish the event (never-drop)."""
        seq = job.last_event_seq + 1
        job = job.model_copy(update={**changes, "updated_at": utcnow(), "last_event_seq": seq})
        event = JobEvent(job_id=job.job_id, seq=seq, at=job.updated_at, state=job.state, stage=job.stage,
                         progress=job.progress, message=message, data=data or {})
        self.store.save(job)
        self.store.add_event(event)
        self.node.put(JOB_EVENTS, event, job=job.job_id)
        return job

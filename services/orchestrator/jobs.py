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
from services.core.waiting import within
from services.orchestrator.pipeline import Report
from services.orchestrator.store import JobStore, utcnow

log = logging.getLogger(__name__)

Pipeline = Callable[[AnalysisRequest, Report], Awaitable[AnalysisAnswer]]
STOP_WAIT_S = 0.8  # within the 2 s a service has to stop


class JobRunner:
    def __init__(self, node: Node, store: JobStore, pipeline: Pipeline, max_queued: int,
                 on_cancel: Callable[[], Awaitable[None]] | None = None) -> None:
        self.node, self.store, self.pipeline, self.max_queued = node, store, pipeline, max_queued
        self.on_cancel = on_cancel
        self._queue: asyncio.Queue[str] = asyncio.Queue()
        self._running: tuple[str, asyncio.Task] | None = None
        self._stopping = False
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
            # Record "running" before the task exists, so a cancel arriving now finds the task to stop.
            job = self._emit(job, state="running", message="started")
            task = asyncio.create_task(self._run(job))
            self._running = (job.job_id, task)
            try:
                await asyncio.wait({task})  # unlike awaiting the task, a cancelled job does not raise here
            except asyncio.CancelledError:
                # The service is stopping, not the job being cancelled: leave the job "running" so the
                # next start marks it interrupted, and let it unwind before the store closes.
                self._stopping = True
                task.cancel()
                await asyncio.wait({task}, timeout=STOP_WAIT_S)
                raise
            finally:
                self._running = None
            if task.cancelled():  # cancelled before its first step: nothing inside recorded it
                self._record_cancel(job.job_id)

    async def _run(self, job: JobStatus) -> None:
        async def report(stage: str, progress: float, message: str, data: dict | None = None) -> None:
            nonlocal job
            job = self._emit(job, stage=stage, progress=progress, message=message, data=data)

        try:
            answer = await self.pipeline(job.request, report)
        except asyncio.CancelledError:
            if self._stopping:
                raise
            await self._after_cancel()
            self._record_cancel(job.job_id)
        except ServiceError as exc:
            self._emit(job, state="failed", message=str(exc), error=JobError(code=exc.code, message=str(exc)))
        except Exception as exc:
            log.exception("pipeline crashed", extra={"job_id": job.job_id})
            self._emit(job, state="failed", message=str(exc), error=JobError(code="internal", message=str(exc)))
        else:
            timings = answer.timings.model_dump(mode="json") if answer.timings else None
            self._emit(job, state="succeeded", progress=1.0, message="done", answer=answer,
                       data={"answer": answer.text, "timings": timings})

    async def _after_cancel(self) -> None:
        """Stop what the job set moving (the arm), best effort: the cancel must not fail on it."""
        if self.on_cancel is None:
            return
        try:
            await within(self.on_cancel(), STOP_WAIT_S)
        except (ServiceError, TimeoutError) as exc:
            log.warning("could not stop after cancelling", extra={"error": str(exc)})

    def _record_cancel(self, job_id: str) -> None:
        job = self.store.get(job_id)
        if job is not None and job.state not in TERMINAL_STATES:
            self._emit(job, state="cancelled", message="cancelled")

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

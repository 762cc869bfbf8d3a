"""The job store keeps jobs and events across reopenings."""

from __future__ import annotations

from pathlib import Path

from schemas.analysis import AnalysisRequest
from schemas.jobs import JobEvent, JobStatus
from services.orchestrator.store import JobStore, utcnow


def job(job_id: str, state: str = "queued") -> JobStatus:
    now = utcnow()
    return JobStatus(job_id=job_id, state=state, request=AnalysisRequest(text="q"), created_at=now, updated_at=now)


def test_jobs_and_events_survive_reopening(tmp_path: Path) -> None:
    path = tmp_path / "jobs.sqlite3"
    store = JobStore(path)
    store.save(job("a"))
    store.save(job("b", "running"))
    store.save(job("a", "succeeded"))
    store.add_event(JobEvent(job_id="a", seq=0, at=utcnow(), state="queued"))
    store.add_event(JobEvent(job_id="a", seq=1, at=utcnow(), state="succeeded"))
    store.close()

    store = JobStore(path)
    assert store.get("a").state == "succeeded"
    assert [j.job_id for j in store.in_state("running")] == ["b"]
    assert [e.seq for e in store.events("a")] == [0, 1]
    assert [e.seq for e in store.events("a", after_seq=0)] == [1]
    assert store.count_active() == 1
    assert store.get("nope") is None

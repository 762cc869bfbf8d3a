"""`tactex analyze TEXT`: ask the running platform a question, follow the job, print the answer."""

from __future__ import annotations

import asyncio
from pathlib import Path

from schemas.analysis import AnalysisAnswer, AnalysisRequest
from schemas.jobs import TERMINAL_STATES, JobEvent, JobQuery, JobStatus
from schemas.rig import GenerateScene, SceneLoad
from schemas.topics import JOB_EVENTS, JOB_GET, JOB_SUBMIT, RIG_SCENE_LOAD
from services.cli.bus_commands import quiet_node
from services.core import Node, ServiceError
from services.core.waiting import within


def scene_request(scene: Path | None, seed: int | None, n_objects: int) -> SceneLoad | None:
    if scene is not None:
        return SceneLoad(text=scene.read_text())
    if seed is not None:
        return SceneLoad(generate=GenerateScene(seed=seed, n_objects=n_objects))
    return None


def object_table(answer: AnalysisAnswer) -> str:
    rows = [("object", "region", "x mm", "y mm", "Shore 00", "±", "ripeness", "note")]
    for o in answer.objects:
        p = o.position_base
        rows.append((o.kind, o.region or "-", f"{p.x * 1000:.0f}" if p else "-", f"{p.y * 1000:.0f}" if p else "-",
                     f"{o.shore00:.1f}" if o.shore00 is not None else "-",
                     f"{o.uncertainty:.1f}" if o.uncertainty is not None else "-", o.ripeness or "-",
                     o.error or ("not found" if p is None else "")))
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    return "\n".join("  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip() for r in rows)


def _progress(event: JobEvent) -> str:
    return f"[{event.progress * 100:3.0f}%] {event.stage or event.state}: {event.message}"


async def follow(node: Node, job_id: str, timeout: float) -> JobStatus:
    """Print each event until the job ends; the job as the orchestrator records it."""
    events = node.subscribe(JOB_EVENTS, job=job_id)
    job = await node.call(JOB_GET, JobQuery(job_id=job_id))
    deadline = asyncio.get_running_loop().time() + timeout
    while job.state not in TERMINAL_STATES:
        left = deadline - asyncio.get_running_loop().time()
        if left <= 0:
            raise TimeoutError
        try:
            event = await within(events.recv(), min(left, 1.0))
        except TimeoutError:
            event = None  # re-read the status: an event may have come before the subscription
        if event is not None and event.seq > job.last_event_seq:
            print(_progress(event), flush=True)
        job = await node.call(JOB_GET, JobQuery(job_id=job_id))
    return job


async def analyze(text: str, timeout: float, scene: SceneLoad | None = None) -> int:
    node = quiet_node()
    try:
        if scene is not None:
            info = await node.call(RIG_SCENE_LOAD, scene)
            print(f"scene {info.name}: {len(info.objects)} objects")
        submitted = await node.call(JOB_SUBMIT, AnalysisRequest(text=text))
        print(f"job {submitted.job_id} queued", flush=True)
        job = await follow(node, submitted.job_id, timeout)
        if job.state == "succeeded" and job.answer:
            print()
            print(job.answer.text)
            print()
            print(object_table(job.answer))
            return 0
        print(f"job {job.state}: {job.error.message if job.error else ''}")
        return 1
    except ServiceError as exc:
        print(f"error: {exc}")
        return 1
    except TimeoutError:
        print(f"no answer within {timeout:g} s")
        return 1
    finally:
        node.close()

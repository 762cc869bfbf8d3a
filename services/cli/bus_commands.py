"""What the command line asks the bus: live services, health, job submission."""

from __future__ import annotations

import asyncio
import logging
from typing import Any

from schemas.analysis import AnalysisRequest
from schemas.health import HealthQuery, ServiceHealth
from schemas.jobs import TERMINAL_STATES, JobQuery
from schemas.topics import HEALTH, JOB_EVENTS, JOB_GET, JOB_SUBMIT, QUERIES, TOPICS
from services.core import CoreSettings, Node, ServiceError

CLI_SERVICE = "cli"


def _quiet_node() -> Node:
    logging.getLogger().setLevel(logging.WARNING)
    return Node(CLI_SERVICE, CoreSettings(connect_timeout_s=2.0), announce=False)


async def live_services() -> list[dict[str, Any]]:
    node = _quiet_node()
    try:
        alive = await node.alive()
        health = {r.instance: r for _, r in await node.call_all(HEALTH, HealthQuery(), timeout=1.0)
                  if isinstance(r, ServiceHealth)}
    finally:
        node.close()
    rows = []
    for service, instance in alive:
        h = health.get(instance)
        rows.append({"service": service, "instance": instance, "state": h.state if h else "no answer",
                     "pid": h.pid if h else None, "uptime_s": round(h.uptime_s, 1) if h else None})
    return rows


async def service_healthy(service: str, timeout: float) -> bool:
    try:
        node = _quiet_node()
    except ServiceError:
        return False
    try:
        for _, result in await node.call_all(HEALTH, HealthQuery(), timeout=timeout, service=service):
            if isinstance(result, ServiceHealth) and result.state != "failing":
                return True
        return False
    finally:
        node.close()


async def analyze(text: str, timeout: float) -> int:
    node = _quiet_node()
    try:
        submitted = await node.call(JOB_SUBMIT, AnalysisRequest(text=text))
        events = node.subscribe(JOB_EVENTS, job=submitted.job_id)
        print(f"job {submitted.job_id} queued")
        job = await node.call(JOB_GET, JobQuery(job_id=submitted.job_id))
        deadline = asyncio.get_running_loop().time() + timeout
        while job.state not in TERMINAL_STATES:
            event = await asyncio.wait_for(events.recv(), max(deadline - asyncio.get_running_loop().time(), 0))
            if event is None:
                break
            print(f"[{event.state}] {event.stage or ''} {event.message}")
            job = await node.call(JOB_GET, JobQuery(job_id=submitted.job_id))
        if job.state == "succeeded" and job.answer:
            print(job.answer.text)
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


def topic_table() -> str:
    lines = ["| name | key | message | delivery |", "|---|---|---|---|"]
    for t in TOPICS.values():
        lines.append(f"| `{t.name}` | `{t.template}` | `{t.model.__name__}` | {t.delivery.value} |")
    lines += ["", "| query | key | request → reply | default timeout |", "|---|---|---|---|"]
    for q in QUERIES.values():
        lines.append(f"| `{q.name}` | `{q.template}` | `{q.request.__name__}` → `{q.reply.__name__}` | "
                     f"{q.timeout_s:g} s |")
    return "\n".join(lines)

"""`GET /health` (aggregated over every service instance) and `GET /services` (what is alive)."""

from __future__ import annotations

from typing import Literal

from fastapi import APIRouter, Response
from pydantic import BaseModel

from gateway.deps import MonitorDep, NodeDep, SettingsDep
from schemas.health import HealthQuery, ServiceHealth
from schemas.topics import HEALTH
from services.core import ServiceError

router = APIRouter(tags=["health"])


class InstanceStatus(BaseModel):
    service: str
    instance: str
    alive: bool
    since: float
    health: ServiceHealth | None = None
    error: str | None = None


class HealthReport(BaseModel):
    status: Literal["ok", "degraded"]
    robot: str
    missing: list[str]
    services: list[InstanceStatus]


@router.get("/services", response_model=list[InstanceStatus])
async def list_services(monitor: MonitorDep) -> list[InstanceStatus]:
    """Every instance the gateway has seen, alive or not, from Zenoh liveliness."""
    return [InstanceStatus(service=i.service, instance=i.instance, alive=i.alive, since=i.since)
            for i in monitor.snapshot()]


@router.get("/health", response_model=HealthReport, responses={503: {"model": HealthReport}})
async def health(node: NodeDep, monitor: MonitorDep, settings: SettingsDep, response: Response) -> HealthReport:
    """200 when every expected service is alive and healthy, 503 (same body) otherwise."""
    answers: dict[str, ServiceHealth | ServiceError] = {}
    for key, result in await node.call_all(HEALTH, HealthQuery(), timeout=settings.health_timeout_s):
        if isinstance(result, ServiceHealth):
            answers[result.instance] = result
        elif key:
            answers[key.rsplit("/", 1)[-1]] = result
    statuses = []
    for inst in monitor.snapshot():
        answer = answers.get(inst.instance)
        statuses.append(InstanceStatus(
            service=inst.service, instance=inst.instance, alive=inst.alive, since=inst.since,
            health=answer if isinstance(answer, ServiceHealth) else None,
            error=None if not inst.alive or isinstance(answer, ServiceHealth)
            else (str(answer) if answer else "no health answer"),
        ))
    missing = monitor.missing(settings.expected_services)
    failing = any(s.alive and (s.health is None or s.health.state == "failing") for s in statuses)
    status = "ok" if not (missing or failing) else "degraded"
    response.status_code = 200 if status == "ok" else 503
    return HealthReport(status=status, robot=node.robot, missing=missing, services=statuses)

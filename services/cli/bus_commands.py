"""What the command line asks the bus: live services, health, job submission."""

from __future__ import annotations

import logging
from typing import Any

from schemas.health import HealthQuery, ServiceHealth
from schemas.topics import HEALTH, QUERIES, TOPICS
from services.core import CoreSettings, Node, ServiceError

CLI_SERVICE = "cli"


def quiet_node() -> Node:
    logging.getLogger().setLevel(logging.WARNING)
    return Node(CLI_SERVICE, CoreSettings(connect_timeout_s=2.0), announce=False)


async def live_services() -> list[dict[str, Any]]:
    node = quiet_node()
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
        node = quiet_node()
    except ServiceError:
        return False
    try:
        for _, result in await node.call_all(HEALTH, HealthQuery(), timeout=timeout, service=service):
            if isinstance(result, ServiceHealth) and result.state != "failing":
                return True
        return False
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

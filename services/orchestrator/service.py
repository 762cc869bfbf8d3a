"""The orchestrator service: answers job requests and runs one job at a time."""

from __future__ import annotations

from functools import partial

from schemas.topics import JOB_CANCEL, JOB_GET, JOB_LIST, JOB_SUBMIT
from services.core import Node
from services.orchestrator.jobs import JobRunner
from services.orchestrator.pipeline import analyze, stop_arm
from services.orchestrator.settings import OrchestratorSettings
from services.orchestrator.store import JobStore


async def main(node: Node, settings: OrchestratorSettings | None = None) -> None:
    settings = settings or OrchestratorSettings()
    store = JobStore(settings.store_path)
    runner = JobRunner(node, store, partial(analyze, node, settings), settings.max_queued,
                       on_cancel=partial(stop_arm, node, settings))
    node.serve(JOB_SUBMIT, runner.submit)
    node.serve(JOB_GET, runner.get)
    node.serve(JOB_CANCEL, runner.cancel)
    node.serve(JOB_LIST, runner.list)
    node.set_health_check(lambda: ("ok", {"active_jobs": store.count_active(), "store": str(settings.store_path)}))
    try:
        await runner.run_forever()
    finally:
        store.close()

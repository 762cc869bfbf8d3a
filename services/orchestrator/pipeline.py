"""The TactEx analysis pipeline: parse → find → touch each object → estimate hardness → answer.

Every step is a typed call to the service that owns it; a missing or failing service fails the job
with that service's typed error. `report` moves the job's stage and progress.
"""

from __future__ import annotations

from collections.abc import Awaitable, Callable

from schemas.analysis import AnalysisAnswer, AnalysisRequest, AnswerRequest, ObjectReport
from schemas.arm import ArmCommandRequest, Home, Probe, Stop
from schemas.hardness import HardnessRequest
from schemas.perception import DetectRequest
from schemas.topics import ARM_COMMAND, DETECT, HARDNESS, LLM_ANSWER, LLM_PARSE
from services.core import InternalError, Node, ServiceUnavailable
from services.orchestrator.settings import OrchestratorSettings

Report = Callable[[str, float, str], Awaitable[None]]

REQUIRED_SERVICES = ("llm", "segmentation", "arm", "tactile")


async def stop_arm(node: Node, settings: OrchestratorSettings) -> None:
    """After a cancel: halt the arm if it is there (a probe may be under way)."""
    if await node.alive("arm"):
        await node.call(ARM_COMMAND, ArmCommandRequest(command=Stop()), arm=settings.arm, timeout=0.5)


async def require_services(node: Node, services: tuple[str, ...] = REQUIRED_SERVICES) -> None:
    alive = {service for service, _ in await node.alive()}
    missing = [s for s in services if s not in alive]
    if missing:
        raise ServiceUnavailable(f"the analysis needs services that are not running: {', '.join(missing)}",
                                 details={"missing": missing})


async def analyze(node: Node, settings: OrchestratorSettings, request: AnalysisRequest,
                  report: Report) -> AnalysisAnswer:
    await report("check", 0.0, "checking services")
    await require_services(node)
    await report("parse", 0.05, "parsing the request")
    plan = await node.call(LLM_PARSE, request)
    await report("segment", 0.1, "finding objects")
    wanted = [o.kind for o in plan.objects]
    found = await node.call(DETECT, DetectRequest(labels=wanted, camera=request.camera))
    targets = [d for d in found.detections if d.centroid_base is not None]
    reports: list[ObjectReport] = []
    for i, detection in enumerate(targets):
        progress = 0.15 + 0.75 * i / max(len(targets), 1)
        await report("touch", progress, f"pressing {detection.label} {i + 1}/{len(targets)}")
        probe = Probe(target=detection.centroid_base, sensor=settings.tactile_sensor)
        result = await node.call(ARM_COMMAND, ArmCommandRequest(command=probe), arm=settings.arm)
        if result.press is None:
            raise InternalError("the arm answered a probe without a press sequence")
        hardness = await node.call(HARDNESS, HardnessRequest(press=result.press))
        reports.append(ObjectReport(kind=detection.label, position_base=detection.centroid_base,
                                    shore00=hardness.shore00, uncertainty=hardness.uncertainty))
    seen = {r.kind for r in reports}
    reports += [ObjectReport(kind=kind) for kind in wanted if kind not in seen]  # "not found" facts
    if targets:
        await node.call(ARM_COMMAND, ArmCommandRequest(command=Home()), arm=settings.arm)
    await report("answer", 0.95, "writing the answer")
    return await node.call(LLM_ANSWER, AnswerRequest(question=request.text, plan=plan, objects=reports))

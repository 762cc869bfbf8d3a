"""The TactEx analysis pipeline: parse → find → touch each object → estimate hardness → answer.

Every step is a typed call to the service that owns it. Parsing and finding must succeed (a failure
fails the job with that service's typed error); after that a failing object (probe refused, model
error, arm gone) is reported as such and the job goes on, so the answer says what could be measured.
`report` moves the job's stage and progress; stage timings travel in the events and the answer.
"""

from __future__ import annotations

import asyncio
import logging
import time
from collections.abc import Awaitable, Callable
from typing import Any

from schemas.analysis import AnalysisAnswer, AnalysisRequest, AnswerRequest, ObjectReport
from schemas.arm import ArmCommandRequest, ArmResult, Home, Probe, Stop
from schemas.hardness import HardnessRequest
from schemas.perception import Detection, DetectRequest
from schemas.topics import ARM_COMMAND, DETECT, HARDNESS, LLM_ANSWER, LLM_PARSE
from services.core import InternalError, Node, ServiceError, ServiceUnavailable
from services.orchestrator.selection import press_order, select, where
from services.orchestrator.settings import OrchestratorSettings
from services.orchestrator.timings import StageClock

log = logging.getLogger(__name__)

Report = Callable[..., Awaitable[None]]  # (stage, progress, message, data=None)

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


async def _probe(node: Node, settings: OrchestratorSettings, detection: Detection, clock: StageClock) -> ArmResult:
    on_top = detection.top_base is not None  # from a centroid, the top may be far above: search from the default
    probe = Probe(target=detection.top_base or detection.centroid_base, sensor=settings.tactile_sensor,
                  max_force_n=settings.probe_max_force_n,
                  search_above_m=settings.probe_search_above_m if on_top else None)
    started = time.perf_counter()
    request = ArmCommandRequest(command=probe, timeout_s=settings.probe_timeout_s)
    result = await node.call(ARM_COMMAND, request, arm=settings.arm, timeout=settings.probe_timeout_s + 5)
    if result.press is None:
        raise InternalError("the arm answered a probe without a press sequence")
    clock.arm(time.perf_counter() - started, robot_total_s=result.duration_s, robot_press_s=result.press.duration_s)
    return result


async def _touch(node: Node, settings: OrchestratorSettings, detection: Detection,
                 clock: StageClock) -> tuple[ObjectReport, ArmResult | None]:
    """Probe one object; a failure becomes the report's `error` (and no press)."""
    found = ObjectReport(kind=detection.label, position_base=where(detection), score=detection.score)
    try:
        return found, await _probe(node, settings, detection, clock)
    except ServiceError as exc:
        return found.model_copy(update={"error": f"probe failed: {exc.message}"}), None


async def _estimate(node: Node, found: ObjectReport, result: ArmResult, clock: StageClock) -> ObjectReport:
    """The object's hardness from its press; a model failure becomes the report's `error`."""
    try:
        with clock.stage("tactile_prediction_s"):
            hardness = await node.call(HARDNESS, HardnessRequest(press=result.press))
    except ServiceError as exc:
        return found.model_copy(update={"error": f"hardness model failed: {exc.message}"})
    return found.model_copy(update={"shore00": hardness.shore00, "uncertainty": hardness.uncertainty})


async def _touch_all(node: Node, settings: OrchestratorSettings, targets: list[Detection], clock: StageClock,
                     report: Report) -> list[ObjectReport]:
    """Press the targets in turn, then send the arm home. Each object's hardness is estimated while the arm
    goes on to the next one (and home after the last): the model's ~0.1 s no longer holds the arm."""
    slots: list[ObjectReport | asyncio.Task[ObjectReport]] = []
    arm_gone: str | None = None

    async def estimate(i: int, found: ObjectReport, result: ArmResult) -> ObjectReport:
        done = await _estimate(node, found, result, clock)
        await report("touch", 0.15 + 0.75 * (i + 1) / len(targets), f"{found.kind} {i + 1}/{len(targets)}: "
                     + (done.error or f"{done.shore00:.1f} Shore 00"), _object_data(done))
        return done

    try:
        for i, detection in enumerate(targets):
            if arm_gone:
                slots.append(ObjectReport(kind=detection.label, position_base=where(detection),
                                          score=detection.score, error=arm_gone))
                continue
            await report("touch", 0.15 + 0.75 * i / len(targets), f"pressing {detection.label} {i + 1}/{len(targets)}")
            found, result = await _touch(node, settings, detection, clock)
            if result is not None:
                slots.append(asyncio.create_task(estimate(i, found, result)))
                continue
            slots.append(found)
            if not await node.alive("arm"):
                arm_gone = "not pressed: the arm service is down"
            await report("touch", 0.15 + 0.75 * (i + 1) / len(targets),
                         f"{detection.label} {i + 1}/{len(targets)}: {found.error}", _object_data(found))
        if targets and not arm_gone:
            await _home(node, settings, clock)
        return [slot if isinstance(slot, ObjectReport) else await slot for slot in slots]
    finally:
        for slot in slots:
            if isinstance(slot, asyncio.Task) and not slot.done():
                slot.cancel()  # a cancelled or failed job leaves no estimate running


async def _answer(node: Node, request: AnswerRequest) -> AnalysisAnswer:
    """The llm service's answer; when it is down or fails, the embedded writer's (same rules, in process)."""
    try:
        return await node.call(LLM_ANSWER, request)
    except ServiceError as exc:
        from services.llm.answerer import Answerer
        from services.llm.settings import LlmSettings

        log.warning("llm.answer failed; writing the embedded answer", extra={"error": str(exc)})
        answer = await Answerer(LlmSettings(backend="rules")).answer(request)
        return answer.model_copy(update={"fallback_reason": f"llm service failed: {exc.message}"})


async def analyze(node: Node, settings: OrchestratorSettings, request: AnalysisRequest,
                  report: Report) -> AnalysisAnswer:
    clock = StageClock()
    await report("check", 0.0, "checking services")
    await require_services(node)
    await report("parse", 0.05, "parsing the request")
    plan = await node.call(LLM_PARSE, request)
    await report("segment", 0.1, "finding objects", {"plan": plan.model_dump(mode="json")})
    with clock.stage("centroid_s"):
        found = await node.call(DETECT, DetectRequest(labels=[o.kind for o in plan.objects], camera=request.camera))
    chosen = select(plan, found.detections)
    targets = press_order(chosen.targets)
    await report("touch", 0.15, f"found {len(found.detections)} objects; pressing {len(targets)}",
                 {"detections": [{"label": d.label, "score": round(d.score, 3)} for d in found.detections],
                  "centroid_s": round(clock.wall.centroid_s, 3)})
    reports = await _touch_all(node, settings, targets, clock, report)
    await report("answer", 0.95, "writing the answer")
    with clock.stage("rest_s"):
        answer = await _answer(node, AnswerRequest(question=request.text, plan=plan,
                                                   objects=reports + chosen.missing))
    timings = clock.finish(objects_pressed=sum(r.shore00 is not None for r in reports))
    return answer.model_copy(update={"timings": timings})


async def _home(node: Node, settings: OrchestratorSettings, clock: StageClock) -> None:
    started = time.perf_counter()
    try:
        result = await node.call(ARM_COMMAND, ArmCommandRequest(command=Home()), arm=settings.arm)
    except ServiceError as exc:  # the measurements stand; the arm's state is the arm service's to report
        log.warning("could not send the arm home", extra={"error": str(exc)})
        return
    clock.arm(time.perf_counter() - started, robot_total_s=result.duration_s, robot_press_s=0.0)


def _object_data(report: ObjectReport) -> dict[str, Any]:
    return {"object": report.model_dump(mode="json", exclude_none=True)}

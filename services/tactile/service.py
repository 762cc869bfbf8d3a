"""The tactile service: contact state for every GelSight frame, against a reference taken on request,
and hardness (Shore 00) of press sequences with the loaded model."""

from __future__ import annotations

import asyncio

from schemas.hardness import HardnessRequest, HardnessResult
from schemas.perception import ContactState, ReferenceSet, SetReference
from schemas.sensors import TactileFrame
from schemas.topics import CONTACT_STATE, HARDNESS, TACTILE_FRAME, TACTILE_REFERENCE
from services.core import BadRequest, Node, RequestTimeout
from services.core.waiting import within
from services.tactile.contact import ContactDetector
from services.tactile.inference import HardnessEstimator
from services.tactile.settings import TactileSettings


async def main(node: Node, settings: TactileSettings | None = None) -> None:
    settings = settings or TactileSettings()
    detector = ContactDetector()
    # Loaded once, before main's first await: the service counts as alive only once it can answer.
    estimator = HardnessEstimator.load(settings.model_dir, settings.mc_samples, settings.mirror_average)
    waiting: list[tuple[float | None, asyncio.Future]] = []  # reference requests: (after_t, reply)
    newest: TactileFrame | None = None
    state = node.publisher(CONTACT_STATE, sensor=settings.sensor)

    def reference_from(frame: TactileFrame) -> ReferenceSet:
        markers = detector.set_reference(frame.image)
        return ReferenceSet(stamp=frame.stamp, sensor=settings.sensor, markers=markers)

    async def take_reference(request: SetReference) -> ReferenceSet:
        if request.sensor != settings.sensor:
            raise BadRequest(f"this tactile service serves {settings.sensor!r}, not {request.sensor!r}")
        if request.after_t is not None and newest is not None and newest.stamp.t >= request.after_t:
            return reference_from(newest)  # the frame asked for is here: no wait for another one
        entry = (request.after_t, asyncio.get_running_loop().create_future())
        waiting.append(entry)
        try:
            return await within(entry[1], settings.reference_timeout_s)
        except TimeoutError as exc:
            raise RequestTimeout(f"no frame from {settings.sensor} within {settings.reference_timeout_s:g} s") from exc
        finally:  # a request given up on must not set the reference later (e.g. on a clock restarted by a new scene)
            if entry in waiting:
                waiting.remove(entry)

    async def hardness(request: HardnessRequest) -> HardnessResult:
        return await asyncio.to_thread(estimator.estimate, request)

    node.serve(TACTILE_REFERENCE, take_reference, sensor=settings.sensor)
    node.serve(HARDNESS, hardness)
    node.set_health_check(lambda: ("ok", {"reference": detector.reference is not None,
                                          "model_id": estimator.model_id}))
    async for frame in node.subscribe(TACTILE_FRAME, sensor=settings.sensor):
        newest = frame
        due = [future for after_t, future in waiting
               if not future.done() and (after_t is None or frame.stamp.t >= after_t)]
        if due:  # a requested reference is this frame, not one judged against the old reference
            reference = reference_from(frame)
            for future in due:
                future.set_result(reference)  # its request takes it out of `waiting`
            continue
        # Frame work (~8 ms) runs off the loop so requests are answered meanwhile.
        metrics = await asyncio.to_thread(detector.evaluate, frame.image)
        if metrics is not None:
            state.put(ContactState(stamp=frame.stamp, sensor=settings.sensor, in_contact=metrics.in_contact,
                                   ssim=metrics.ssim, marker_displacement_px=metrics.marker_displacement_px))

"""The MULSA policy service: a trained policy closed loop over the bus.

MULSA_START runs an episode: per control tick it gathers the observation from the canonical sensor
topics (services.mulsa.streams), builds the training-time sample from the episode's history
(services.mulsa.history), decides, publishes the decision with each modality's attention share
(MULSA_STEP) and sends the delta step to the arm service, waiting for it before the next tick. The episode
ends on MULSA_STOP, after `max_steps` ticks (timeout), on an e-stop or on an error; MULSA_STATUS reports
every change. Success is not the policy's to judge: whoever runs the episode (an operator, `tactex eval
mulsa` reading the rig's truth) stops it.
"""

from __future__ import annotations

import asyncio
import logging
import time
from typing import Any

import torch

from schemas.arm import ArmCommandRequest, DeltaStep
from schemas.base import Stamp
from schemas.health import HealthState
from schemas.mulsa import PolicyStart, PolicyStatus, PolicyStep, PolicyStop, StopReason
from schemas.topics import ARM_COMMAND, ARM_ESTOP, MULSA_START, MULSA_STATUS, MULSA_STEP, MULSA_STOP
from services.core import BadRequest, Conflict, Node, ServiceError
from services.mulsa.history import EpisodeHistory
from services.mulsa.policy.checkpoints import load_checkpoint
from services.mulsa.policy.ensemble import load_members
from services.mulsa.policy.predict import Decision, decide
from services.mulsa.policy.prior import logit_bias
from services.mulsa.settings import MulsaSettings
from services.mulsa.streams import SensorStreams

log = logging.getLogger(__name__)
STOP_WAIT_S = 2.0


def arm_step(task: str, delta: tuple[float, ...]) -> DeltaStep:
    """The decision's end-effector delta as the arm service's primitive."""
    if task == "packing":
        dx, dy, dz = delta
        return DeltaStep(dx_m=dx, dy_m=dy, dz_m=dz)
    dx, dphi = delta
    return DeltaStep(dx_m=dx, drot_rad=dphi)


class EpisodeRunner:
    """Owns at most one running episode of the loaded policy."""

    def __init__(self, node: Node, settings: MulsaSettings) -> None:
        self.node, self.settings = node, settings
        torch.set_num_threads(settings.threads)
        self.model, card = load_checkpoint(settings.model_dir)
        self.config = self.model.config
        self.logit_bias = logit_bias(card, settings.prior_correction)
        self.members = load_members(self.config, settings.ensemble_dirs, settings.prior_correction)
        self.model_id = "+".join([f"{card['model']}-{card['task']}-{card['profile']}-{card['weights_sha256'][:8]}",
                                  *(m.weights_sha256[:8] for m in self.members)])
        self.streams = SensorStreams(node, settings, wants_wrist="wrist" in self.config.modalities,
                                     wants_torques="torques" in self.config.modalities)
        self.status = PolicyStatus(state="idle", model_id=self.model_id, task=self.config.task)
        self._task: asyncio.Task | None = None
        self._unwinding: asyncio.Task | None = None  # the last stopped episode's task, until it is done
        self._status_pub = node.publisher(MULSA_STATUS)
        self._steps_pub = node.publisher(MULSA_STEP)

    def _set(self, **update: Any) -> PolicyStatus:
        self.status = self.status.model_copy(update=update)
        self._status_pub.put(self.status)
        return self.status

    async def start(self, request: PolicyStart) -> PolicyStatus:
        if request.task != self.config.task:
            raise BadRequest(f"the loaded policy ({self.model_id}) is for {self.config.task}, not {request.task}")
        if self._task is not None and not self._task.done():
            raise Conflict(f"episode {self.status.episode!r} is running; stop it first")
        if self._unwinding is not None and not self._unwinding.done():
            # a stopped episode whose tick has not unwound yet could still send the arm one more step
            await asyncio.wait({self._unwinding}, timeout=STOP_WAIT_S)
            if not self._unwinding.done():
                raise Conflict("the previous episode is still unwinding after its stop; try again shortly")
        status = self._set(state="running", episode=request.episode, steps=0, reason=None, message="")
        self._task = asyncio.create_task(self._run(request), name=f"mulsa.{request.episode}")
        return status

    async def stop(self, request: PolicyStop) -> PolicyStatus:
        await self._end("stopped", request.reason)
        return self.status

    async def estop(self, reason: str) -> None:
        await self._end("estop", reason)

    async def _end(self, reason: StopReason, message: str) -> None:
        task, self._task = self._task, None
        if task is None or task.done():
            return
        self._unwinding = task
        task.cancel()
        # A stop answers promptly even if the tick it interrupts is slow to unwind (a busy CPU).
        await asyncio.wait({task}, timeout=STOP_WAIT_S)
        if not task.done():
            log.warning("episode task still unwinding after stop", extra={"episode": self.status.episode})
        self._set(state="stopped", reason=reason, message=message)

    async def _run(self, request: PolicyStart) -> None:
        history = EpisodeHistory(self.config.task, mic=self.config.mic)
        last_t: float | None = None
        try:
            for step in range(request.max_steps):
                observation = await self.streams.next_tick(last_t)
                history.add(observation.tick, observation.audio)
                started = time.perf_counter()
                decision: Decision = await asyncio.to_thread(decide, self.model, history.sample(), self.logit_bias,
                                                         self.members)
                if not self._current():
                    return  # stopped, though the cancel did not reach this task: never step the arm again
                self._steps_pub.put(PolicyStep(
                    stamp=Stamp(t=observation.t, frame_id="policy"), episode=request.episode, step=step,
                    label=decision.label, delta=list(decision.delta), probabilities=list(decision.probabilities),
                    attention=decision.attention, inference_ms=(time.perf_counter() - started) * 1e3))
                command = ArmCommandRequest(command=arm_step(self.config.task, decision.delta),
                                            timeout_s=self.settings.arm_timeout_s)
                await self.node.call(ARM_COMMAND, command, arm=self.settings.arm,
                                     timeout=self.settings.arm_timeout_s + 1.0)
                last_t = observation.t
                self.status = self.status.model_copy(update={"steps": step + 1})
            if self._current():
                self._set(state="stopped", reason="timeout", message=f"{request.max_steps} steps")
        except ServiceError as exc:
            log.warning("episode failed", extra={"episode": request.episode, "error": exc.message})
            if self._current():  # a stopped episode's late error is not the next episode's status
                self._set(state="failed", reason="error", message=exc.message)

    def _current(self) -> bool:
        """Whether the calling task is the running episode's (a stop hands the episode over at once)."""
        return self._task is asyncio.current_task()


async def main(node: Node, settings: MulsaSettings | None = None) -> None:
    settings = settings or MulsaSettings()
    runner = EpisodeRunner(node, settings)  # the model loads before the service counts as alive
    node.serve(MULSA_START, runner.start)
    node.serve(MULSA_STOP, runner.stop)

    def health() -> tuple[HealthState, dict[str, Any]]:
        return "ok", {"model_id": runner.model_id, "state": runner.status.state, "episode": runner.status.episode,
                      "steps": runner.status.steps}

    node.set_health_check(health)
    log.info("mulsa up", extra={"model_id": runner.model_id, "task": runner.config.task,
                                "prior_correction": settings.prior_correction})

    async def watch_estops() -> None:
        async for estop in node.subscribe(ARM_ESTOP, arm=settings.arm):
            if estop.engaged:
                await runner.estop(estop.reason)

    async with asyncio.TaskGroup() as group:
        group.create_task(runner.streams.follow())
        group.create_task(watch_estops())

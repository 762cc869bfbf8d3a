"""The task rig service (`task_rig`): one MULSA task world behind the TactEx rig's device interface,
stepped in lockstep with the arm's moves.

- `RIG_TASK_RESET` builds and resets an episode and publishes its first observation.
- `RIG_ARM_MOVE` with a `pose` advances the task exactly one control step towards that TCP target,
  publishes the step's streams and answers with the measured TCP. Joint moves, `tool_down` and targets
  far from the TCP are refused (BadRequest).
- `RIG_ARM_STOP` holds: no physics step.
- Between moves no physics runs; the last arm state is re-sent at `idle_republish_hz` (wall clock) so
  the arm driver keeps a live state stream.
"""

from __future__ import annotations

import asyncio
import math
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import Any, TypeVar

from schemas.mulsa import TaskInfo, TaskReset
from schemas.rig import RigArmMove, RigArmMoveResult, RigArmStop
from schemas.topics import RIG_ARM_MOVE, RIG_ARM_STOP, RIG_TASK_RESET
from services.core import BadRequest, Node, ServiceUnavailable
from sim_rig.tasks import TASKS
from sim_rig.tasks.lockstep import Snapshot, TaskWorld
from sim_rig.tasks.messages import Streams, pose_msg, se3_of
from sim_rig.tasks.settings import TaskRigSettings

T = TypeVar("T")


class TaskRig:
    """The episode, its worker thread and its streams; one request at a time touches the task."""

    def __init__(self, node: Node, settings: TaskRigSettings) -> None:
        self.settings = settings
        self.world = TaskWorld(settings.task, settings.max_step_m, math.radians(settings.max_step_deg),
                               settings.arm_stiffness)
        self.streams = Streams(node, settings, settings.task)
        self._worker = ThreadPoolExecutor(max_workers=1, thread_name_prefix="task-rig")  # MuJoCo/GL thread
        self._lock = asyncio.Lock()
        self.last: Snapshot | None = None

    async def _on_worker(self, fn: Callable[..., T], *args: Any) -> T:
        return await asyncio.get_running_loop().run_in_executor(self._worker, fn, *args)

    async def reset(self, request: TaskReset) -> TaskInfo:
        async with self._lock:
            info, snap = await self._on_worker(self.world.reset, request)
            self.streams.restart_clock(snap.time_s)
            self._publish(snap)
            return info

    async def move(self, request: RigArmMove) -> RigArmMoveResult:
        if request.pose is None:
            raise BadRequest("the task rig takes TCP pose targets only (lockstep delta steps), not joint moves",
                             details={"reason": "JointMove"})
        if request.tool_down:
            raise BadRequest("the task rig takes full TCP poses; tool_down is not supported",
                             details={"reason": "ToolDown"})
        target = se3_of(request.pose)
        async with self._lock:
            if self.last is None:
                raise ServiceUnavailable("no episode yet: call rig.task.reset")
            snap = await self._on_worker(self.world.step_to, target)
            self._publish(snap)
            return RigArmMoveResult(completed=True, tcp=pose_msg(snap.tcp), duration_s=snap.dt_s)

    async def stop(self, _: RigArmStop) -> RigArmMoveResult:
        """Hold: lockstep moves are over when answered, so there is nothing to cut short."""
        if self.last is None:
            raise ServiceUnavailable("no episode yet: call rig.task.reset")
        return RigArmMoveResult(completed=False, tcp=pose_msg(self.last.tcp), duration_s=0.0)

    def _publish(self, snap: Snapshot) -> None:
        request = self.world.request
        assert request is not None
        self.last = snap
        self.streams.publish(snap, request.variant, request.seed)

    async def republish_idle(self) -> None:
        """While no move runs, re-send the last arm state at the idle rate (same stamp)."""
        period = 1.0 / self.settings.idle_republish_hz
        while True:
            await asyncio.sleep(period)
            if not self._lock.locked():
                self.streams.republish_arm_state()

    def health(self) -> tuple[str, dict[str, Any]]:
        request, snap = self.world.request, self.last
        if request is None or snap is None:
            return "degraded", {"task": self.settings.task, "episode": "starting"}
        return "ok", {"task": self.settings.task, "variant": request.variant, "seed": request.seed,
                      "step": snap.step, "sim_time_s": round(snap.time_s, 3), "done": snap.done}

    async def close(self) -> None:
        async with self._lock:
            await self._on_worker(self.world.close)
        self._worker.shutdown(wait=True)


async def main(node: Node, settings: TaskRigSettings | None = None) -> None:
    settings = settings or TaskRigSettings()
    rig = TaskRig(node, settings)
    node.serve(RIG_TASK_RESET, rig.reset)
    node.serve(RIG_ARM_MOVE, rig.move, arm=settings.arm)
    node.serve(RIG_ARM_STOP, rig.stop, arm=settings.arm)
    node.set_health_check(rig.health)
    variant = settings.variant or TASKS[settings.task].variants[0]
    try:
        # the first episode, so the arm driver finds a state stream when it starts
        await rig.reset(TaskReset(variant=variant, seed=settings.seed))
        await rig.republish_idle()
    finally:
        await rig.close()

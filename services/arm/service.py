"""The arm service: ARM_COMMAND through the executor, ARM_STATE out, ARM_ESTOP in, WRENCH watched."""

from __future__ import annotations

import asyncio
import logging

from schemas.arm import ArmCommand, ArmCommandRequest, ArmResult, ArmState, DeltaStep, Home, MoveTo, Probe
from schemas.topics import ARM_COMMAND, ARM_ESTOP, ARM_STATE, WRENCH
from services.arm.backends import make_driver
from services.arm.executor import Executor
from services.arm.motion import Motion
from services.arm.probe import Prober
from services.arm.safety import ForceGuard, check_workspace
from services.arm.settings import ArmSettings
from services.arm.tactile_client import TactileClient
from services.core import InternalError, Node, ServiceError, ServiceUnavailable
from services.core.waiting import within

log = logging.getLogger(__name__)


async def main(node: Node, settings: ArmSettings | None = None) -> None:
    settings = settings or ArmSettings()
    driver = make_driver(node, settings)
    force = ForceGuard(node.subscribe(WRENCH, capacity=64, sensor=settings.wrench_sensor))
    motion = Motion(driver, settings, force)
    tactile = TactileClient(node, settings.tactile_timeout_s)
    tactile.watch(settings.tactile_sensor)
    prober = Prober(motion, tactile, settings)
    ready = asyncio.Event()

    async def run(command: ArmCommand) -> ArmResult:
        started = driver.now()
        press = None
        if isinstance(command, MoveTo):
            await motion.move_to(command)
        elif isinstance(command, Home):
            await motion.home()
        elif isinstance(command, DeltaStep):
            await motion.delta_step(command)
        elif isinstance(command, Probe):
            press = await prober.probe(command)
        else:
            raise InternalError(f"no primitive for {command.kind}")
        return ArmResult(kind=command.kind, final_state=state_now(), press=press, duration_s=driver.now() - started)

    executor = Executor(run, lambda emergency: driver.halt(emergency), driver.release, settings.queue_size)

    def state_now() -> ArmState | None:
        if driver.latest is None:
            return None
        return driver.latest.model_copy(update={"arm": settings.arm, "estopped": executor.estop is not None})

    async def command(request: ArmCommandRequest) -> ArmResult:
        try:  # a command that comes while the backend connects waits a little, rather than failing
            await within(ready.wait(), settings.connect_wait_s)
        except TimeoutError:
            raise ServiceUnavailable(f"arm backend {settings.backend!r} is not connected") from None
        cmd = request.command
        # Refuse what can be refused before it queues: a bad target answers now, not after the queue.
        if isinstance(cmd, MoveTo):
            check_workspace(settings, cmd.pose.position)
        elif isinstance(cmd, DeltaStep):
            motion.delta_target(cmd)  # the step sizes; the box is checked from the TCP when it runs
        elif isinstance(cmd, Probe):
            prober.check(cmd)
        return await executor.submit(cmd, request.timeout_s)

    state_pub = node.publisher(ARM_STATE, arm=settings.arm)
    driver.on_state = lambda _: state_pub.put(state_now())
    node.serve(ARM_COMMAND, command, arm=settings.arm)
    estops = node.subscribe(ARM_ESTOP, arm=settings.arm)
    node.set_health_check(lambda: ("ok" if ready.is_set() and executor.estop is None else "degraded",
                                   {"backend": settings.backend, "estopped": executor.estop is not None,
                                    "busy": executor.busy}))

    async def watch_estops() -> None:
        async for estop in estops:
            try:
                if estop.engaged:
                    log.warning("e-stop engaged", extra={"reason": estop.reason})
                    await executor.engage(estop)
                elif executor.estop is not None:
                    log.info("e-stop released")
                    await executor.disengage()
            except ServiceError as exc:  # the latch holds whatever the backend said; keep listening
                log.error("e-stop handling failed", extra={"error": str(exc)})
            if driver.latest is not None:
                state_pub.put(state_now())

    tasks = [asyncio.create_task(watch_estops()), asyncio.create_task(force.run())]
    try:
        await driver.start()
        ready.set()
        log.info("arm ready", extra={"backend": settings.backend, "arm": settings.arm})
        await executor.serve()
    finally:
        for task in tasks:
            task.cancel()
        await driver.close()

"""A peer process for contract tests: `python -m tests.helpers.bus_peer MODE [ARGS]`.

Modes:
  responder            serve JOB_GET: job ids "slow" (sleeps 5 s), "missing" (NotFound),
                       "crash" (a bug: RuntimeError); anything else answers a JobStatus
  publish-events N     publish N JobEvents (never-drop) on job "flood" once a subscriber matches
  publish-scale N HZ   publish N ScaleReadings (latest-wins) at HZ
  publish-rgbd HZ      publish 320×240 RGB-D frames on camera "table" at HZ until stopped
  idle [NAME]          only be alive, as service NAME (default peer-idle)
  slow-llm             be the "llm" service, whose parse never finishes (a job stays running)
"""

from __future__ import annotations

import asyncio
import sys
from datetime import UTC, datetime

import numpy as np

from schemas.analysis import AnalysisPlan, AnalysisRequest
from schemas.base import Stamp
from schemas.jobs import JobEvent, JobQuery, JobStatus
from schemas.sensors import CameraIntrinsics, RgbdFrame, ScaleReading
from schemas.topics import CAMERA_RGBD, JOB_EVENTS, JOB_GET, LLM_PARSE, SCALE_READING
from services.core import Node, NotFound, run


async def wait_for_subscriber(pub) -> None:  # noqa: ANN001
    while not pub.has_subscribers:
        await asyncio.sleep(0.01)


async def responder(node: Node) -> None:
    async def get(query: JobQuery) -> JobStatus:
        if query.job_id == "slow":
            await asyncio.sleep(5)
        if query.job_id == "missing":
            raise NotFound(f"no job {query.job_id}")
        if query.job_id == "crash":
            raise RuntimeError("handler bug")
        now = datetime.now(UTC)
        return JobStatus(job_id=query.job_id, state="queued", request=AnalysisRequest(text="ping"),
                         created_at=now, updated_at=now)

    node.serve(JOB_GET, get)
    await asyncio.Event().wait()


async def publish_events(node: Node, n: int) -> None:
    pub = node.publisher(JOB_EVENTS, job="flood")
    await wait_for_subscriber(pub)
    for seq in range(n):
        pub.put(JobEvent(job_id="flood", seq=seq, at=datetime.now(UTC), state="running"))
    await asyncio.Event().wait()  # stay up so the test, not our exit, decides when delivery is over


async def publish_scale(node: Node, n: int, hz: float) -> None:
    pub = node.publisher(SCALE_READING, scale="table")
    await wait_for_subscriber(pub)
    for seq in range(n):
        pub.put(ScaleReading(stamp=Stamp(seq=seq), scale="table", grams=float(seq)))
        await asyncio.sleep(1 / hz)
    await asyncio.Event().wait()


async def publish_rgbd(node: Node, hz: float) -> None:
    pub = node.publisher(CAMERA_RGBD, camera="table")
    intr = CameraIntrinsics(width=320, height=240, fx=300, fy=300, cx=160, cy=120)
    rng = np.random.default_rng(0)
    seq = 0
    while True:
        # Red with noise: colours must survive the JPEG relay, and noise keeps each JPEG large
        # (~100 kB) so a stalled WebSocket client really fills its buffers.
        rgb = rng.integers(0, 40, (240, 320, 3), dtype=np.uint8)
        rgb[:, :, 0] += 200
        pub.put(RgbdFrame(stamp=Stamp(seq=seq), camera="table", rgb=rgb,
                          depth=np.full((240, 320), 0.5, np.float32), intrinsics=intr))
        seq += 1
        await asyncio.sleep(1 / hz)


async def slow_llm(node: Node) -> None:
    async def parse(_: AnalysisRequest) -> AnalysisPlan:
        await asyncio.sleep(3600)
        raise AssertionError("unreachable")

    node.serve(LLM_PARSE, parse)
    await asyncio.Event().wait()


def main() -> None:
    mode, args = sys.argv[1], sys.argv[2:]
    mains = {
        "responder": responder,
        "publish-events": lambda node: publish_events(node, int(args[0])),
        "publish-scale": lambda node: publish_scale(node, int(args[0]), float(args[1])),
        "publish-rgbd": lambda node: publish_rgbd(node, float(args[0])),
        "idle": lambda node: asyncio.Event().wait(),
        "slow-llm": slow_llm,
    }
    names = {"idle": args[0] if args else "peer-idle", "slow-llm": "llm"}
    run(names.get(mode, f"peer-{mode}"), mains[mode])


if __name__ == "__main__":
    main()

"""Bus benchmark: the typed runtime (`services.core`) against raw zenoh-python, side by side.

Every figure crosses real OS processes through a Zenoh router of its own on a free loopback port:

1. request/reply round trip, p50/p99: `await node.call(HEALTH, ...)` against a `Node`'s built-in
   health responder, vs `session.get` on a raw queryable answering the same reply bytes;
2. 640×480 RGB-D frames/s decoded by a subscriber process: `async for` over `CAMERA_RGBD`, vs a raw
   callback subscriber rebuilding the arrays with `np.frombuffer` (same byte count, same QoS);
3. codec encode+decode of one 640×480 RGB-D frame in-process (median).

Prints a table, then one JSON object as the last line of stdout, and writes the same figures to
`docs/results/bus.md` and `bus.json`. A missed target is reported (FAIL, `passed`), not an error.
Run from the repository root:

    python -m benchmarks.bus        # or: make bench
"""

from __future__ import annotations

import asyncio
import json
import multiprocessing as mp
import os
import signal
import socket
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from multiprocessing.synchronize import Event as MpEvent
from typing import Any, Protocol

import numpy as np
import zenoh

from schemas.base import Stamp
from schemas.codec import decode, encode
from schemas.health import HealthQuery
from schemas.sensors import CameraIntrinsics, RgbdFrame
from schemas.topics import CAMERA_RGBD, HEALTH, Delivery
from services.core import Node
from services.core import reports as results
from services.core.router import RouterSettings, run_router
from services.core.runtime import run_loop
from services.core.session import zenoh_config
from services.core.settings import CoreSettings

WIDTH, HEIGHT = 640, 480
RGB_BYTES = WIDTH * HEIGHT * 3

SERVER_SERVICE, SERVER_INSTANCE = "bench-server", "bench0"
CAMERA = "bench"
RAW_RTT_KEY = "bench/raw/rtt"
RAW_FRAME_KEY = "bench/raw/rgbd"

RTT_WARMUP = 300
RTT_CALLS = 2000
RTT_BLOCK = 100  # typed and raw alternate in blocks so drift (CPU frequency, other load) hits both alike
FRAME_WARMUP_S = 0.5
FRAME_WINDOW_S = 3.0
CODEC_ITERS = 500

CHILD_MAX_S = 30.0  # a child stops on its own after this even if the parent died without telling it
ROUTER_MAX_S = 120.0  # the router outlives every phase, but not a crashed parent
READY_TIMEOUT_S = 10.0

TARGET_RTT_RATIO = 1.3
TARGET_RTT_P99_MS = 2.0
TARGET_FPS = 500.0
TARGET_FPS_RATIO = 0.5
TARGET_CODEC_MS = 0.5


class Counter(Protocol):
    """A shared integer from `ctx.Value("q", 0, lock=False)`: one writer, racy reads are fine here."""

    value: int


def log(message: str) -> None:
    # Progress goes to stderr so stdout holds only the table and the JSON line.
    print(f"[bench] {message}", file=sys.stderr, flush=True)


# --- shared helpers ----------------------------------------------------------------------------------
def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def wait_port(port: int, timeout: float) -> None:
    deadline = time.monotonic() + timeout
    while True:
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=0.2):
                return
        except OSError:
            if time.monotonic() > deadline:
                raise RuntimeError(f"router did not listen on port {port} within {timeout:g} s") from None
            time.sleep(0.05)


def client_settings(endpoint: str, instance: str | None = None) -> CoreSettings:
    extra = {"instance": instance} if instance else {}
    return CoreSettings(zenoh_connect=[endpoint], connect_timeout_s=READY_TIMEOUT_S, log_level="WARNING", **extra)


def raw_session(endpoint: str) -> zenoh.Session:
    # Same transport config as the typed runtime, so only the Python layer above it differs.
    return zenoh.open(zenoh_config(client_settings(endpoint)))


def frame_arrays() -> tuple[np.ndarray, np.ndarray, CameraIntrinsics]:
    rng = np.random.default_rng(0)
    rgb = rng.integers(0, 256, size=(HEIGHT, WIDTH, 3), dtype=np.uint8)
    depth = rng.random((HEIGHT, WIDTH), dtype=np.float32)
    intrinsics = CameraIntrinsics(width=WIDTH, height=HEIGHT, fx=600.0, fy=600.0, cx=320.0, cy=240.0)
    return rgb, depth, intrinsics


def make_frame(rgb: np.ndarray, depth: np.ndarray, intrinsics: CameraIntrinsics, seq: int) -> RgbdFrame:
    return RgbdFrame(stamp=Stamp(seq=seq, frame_id=CAMERA), camera=CAMERA, rgb=rgb, depth=depth,
                     intrinsics=intrinsics)


def percentile_ms(samples_ns: list[int], q: float) -> float:
    return float(np.percentile(np.asarray(samples_ns, dtype=np.float64), q)) / 1e6


def median_ms(fn: Callable[[], object], iterations: int) -> float:
    samples = []
    for _ in range(iterations):
        start = time.perf_counter_ns()
        fn()
        samples.append(time.perf_counter_ns() - start)
    return percentile_ms(samples, 50)


# --- child processes (spawned: each imports this module afresh) --------------------------------------
def router_main(endpoint: str) -> None:
    # run_router stops on SIGTERM; the timer sends one itself should the parent never do so.
    watchdog = threading.Timer(ROUTER_MAX_S, os.kill, (os.getpid(), signal.SIGTERM))
    watchdog.daemon = True  # must not hold the process open after a normal stop
    watchdog.start()
    run_router(RouterSettings(listen=[endpoint], log_level="WARNING"))


def rtt_server_main(endpoint: str, ready: MpEvent, stop: MpEvent) -> None:
    run_loop(_rtt_server(endpoint, ready, stop))


async def _rtt_server(endpoint: str, ready: MpEvent, stop: MpEvent) -> None:
    raw = raw_session(endpoint)
    try:
        # A Node answers HEALTH on tactex/{robot}/health/{service}/{instance} by itself.
        async with Node(SERVER_SERVICE, client_settings(endpoint, SERVER_INSTANCE)) as node:
            reply = bytes(encode(node.health()))  # raw answers the same bytes, so the wire size matches

            def on_query(query: zenoh.Query) -> None:
                query.reply(RAW_RTT_KEY, reply)

            queryable = raw.declare_queryable(RAW_RTT_KEY, zenoh.handlers.Callback(on_query))
            try:
                ready.set()
                await asyncio.to_thread(stop.wait, CHILD_MAX_S)
            finally:
                queryable.undeclare()
    finally:
        raw.close()


def publisher_main(endpoint: str, mode: str, stop: MpEvent, sent: Counter) -> None:
    rgb, depth, intrinsics = frame_arrays()
    deadline = time.monotonic() + CHILD_MAX_S
    if mode == "typed":
        run_loop(_typed_publisher(endpoint, rgb, depth, intrinsics, stop, sent, deadline))
        return
    session = raw_session(endpoint)
    try:
        # Same QoS as the typed latest-wins publisher (see services.core.pubsub._qos).
        pub = session.declare_publisher(RAW_FRAME_KEY, congestion_control=zenoh.CongestionControl.DROP,
                                        reliability=zenoh.Reliability.BEST_EFFORT)
        while not stop.is_set() and time.monotonic() < deadline:
            pub.put(rgb.tobytes() + depth.tobytes())  # a raw user serialises every frame too
            sent.value += 1
        pub.undeclare()
    finally:
        session.close()


async def _typed_publisher(endpoint: str, rgb: np.ndarray, depth: np.ndarray, intrinsics: CameraIntrinsics,
                           stop: MpEvent, sent: Counter, deadline: float) -> None:
    async with Node("bench-camera", client_settings(endpoint)) as node:
        pub = node.publisher(CAMERA_RGBD, camera=CAMERA)
        seq = 0
        # Latest-wins puts never block, so a tight loop is the publisher's top speed.
        while not stop.is_set() and time.monotonic() < deadline:
            pub.put(make_frame(rgb, depth, intrinsics, seq))
            seq += 1
            sent.value += 1


class ChildGroup:
    """Spawned children that are always stopped: stop event first, then SIGTERM, then SIGKILL."""

    def __init__(self) -> None:
        self.ctx = mp.get_context("spawn")
        self._procs: list[tuple[mp.process.BaseProcess, MpEvent | None]] = []

    def start(self, target: Callable[..., None], *args: Any, stop: MpEvent | None = None) -> mp.process.BaseProcess:
        proc = self.ctx.Process(target=target, args=args, daemon=True, name=target.__name__)
        proc.start()
        self._procs.append((proc, stop))
        return proc

    def stop(self, proc: mp.process.BaseProcess, stop: MpEvent | None = None, grace: float = 3.0) -> None:
        if stop is not None:
            stop.set()
            proc.join(grace)
        if proc.is_alive():
            proc.terminate()
            proc.join(grace)
        if proc.is_alive():
            proc.kill()
            proc.join()

    def stop_all(self) -> None:
        for proc, stop in reversed(self._procs):
            self.stop(proc, stop)
        self._procs.clear()


# --- 1. request/reply round trip ---------------------------------------------------------------------
@dataclass
class RttResult:
    typed_ns: list[int]
    raw_ns: list[int]


async def bench_rtt(endpoint: str) -> RttResult:
    raw = raw_session(endpoint)
    try:
        async with Node("bench-client", client_settings(endpoint)) as node:

            async def typed_call() -> None:
                await node.call(HEALTH, HealthQuery(), service=SERVER_SERVICE, instance=SERVER_INSTANCE)

            def raw_call() -> None:
                # Blocks the loop thread, which has nothing else to do meanwhile.
                got = 0
                for reply in raw.get(RAW_RTT_KEY, timeout=HEALTH.timeout_s):
                    if reply.ok is None:
                        raise RuntimeError(f"raw query failed: {reply.err.payload.to_bytes()!r}")
                    reply.ok.payload.to_bytes()
                    got += 1
                if not got:
                    raise RuntimeError("raw query got no reply")

            # The responder's declaration reaches this client through the router a little after `ready`.
            deadline = time.monotonic() + READY_TIMEOUT_S
            while True:
                try:
                    await typed_call()
                    raw_call()
                    break
                except Exception:
                    if time.monotonic() > deadline:
                        raise
                    await asyncio.sleep(0.05)
            for _ in range(RTT_WARMUP):
                await typed_call()
                raw_call()

            result = RttResult([], [])
            for block in range(RTT_CALLS // RTT_BLOCK):
                order = ("typed", "raw") if block % 2 == 0 else ("raw", "typed")
                for kind in order:
                    for _ in range(RTT_BLOCK):
                        start = time.perf_counter_ns()
                        if kind == "typed":
                            await typed_call()
                            result.typed_ns.append(time.perf_counter_ns() - start)
                        else:
                            raw_call()
                            result.raw_ns.append(time.perf_counter_ns() - start)
            return result
    finally:
        raw.close()


# --- 2. frames per second ----------------------------------------------------------------------------
@dataclass
class FrameResult:
    decoded_per_s: float = 0.0
    published_per_s: float = 0.0
    arrived: int = 0  # handed to the subscriber by Zenoh during the window
    decoded: int = 0


class FrameWindow:
    """Counts decoded frames in a fixed window that opens once the stream is warm."""

    def __init__(self, sent: Counter) -> None:
        self.sent = sent
        self.warm_until: int | None = None
        self.t0 = 0
        self.sent0 = 0
        self.count = 0
        self.result: FrameResult | None = None

    def tick(self) -> bool:
        """One more frame decoded; True once the window is complete."""
        now = time.perf_counter_ns()
        if self.warm_until is None:
            self.warm_until = now + int(FRAME_WARMUP_S * 1e9)
            return False
        if self.t0 == 0:
            if now >= self.warm_until:
                self.t0, self.sent0 = now, self.sent.value
            return False
        self.count += 1
        elapsed_s = (now - self.t0) / 1e9
        if elapsed_s < FRAME_WINDOW_S:
            return False
        self.result = FrameResult(decoded_per_s=self.count / elapsed_s,
                                  published_per_s=(self.sent.value - self.sent0) / elapsed_s,
                                  decoded=self.count)
        return True


FRAME_TIMEOUT_S = READY_TIMEOUT_S + FRAME_WARMUP_S + FRAME_WINDOW_S


async def bench_frames_typed(endpoint: str, children: ChildGroup) -> FrameResult:
    async with Node("bench-viewer", client_settings(endpoint)) as node:
        assert CAMERA_RGBD.delivery is Delivery.LATEST_WINS
        sub = node.subscribe(CAMERA_RGBD, camera=CAMERA)
        stop, sent = children.ctx.Event(), children.ctx.Value("q", 0, lock=False)
        proc = children.start(publisher_main, endpoint, "typed", stop, sent, stop=stop)
        window = FrameWindow(sent)
        arrived0 = 0

        async def consume() -> None:
            nonlocal arrived0
            async for frame in sub:  # each item is a decoded RgbdFrame
                assert frame.rgb.shape == (HEIGHT, WIDTH, 3)
                if window.t0 == 0:
                    arrived0 = sub.received
                if window.tick():
                    return

        try:
            await asyncio.wait_for(consume(), FRAME_TIMEOUT_S)
        except TimeoutError:
            log("typed frames: the window did not complete in time")
        finally:
            children.stop(proc, stop)
        result = window.result or FrameResult()
        result.arrived = sub.received - arrived0
        return result


def bench_frames_raw(endpoint: str, children: ChildGroup) -> FrameResult:
    session = raw_session(endpoint)
    try:
        stop, sent = children.ctx.Event(), children.ctx.Value("q", 0, lock=False)
        window = FrameWindow(sent)
        done = threading.Event()

        def on_sample(sample: zenoh.Sample) -> None:
            if done.is_set():
                return
            data = sample.payload.to_bytes()
            rgb = np.frombuffer(data, np.uint8, count=RGB_BYTES).reshape(HEIGHT, WIDTH, 3)
            depth = np.frombuffer(data, np.float32, offset=RGB_BYTES).reshape(HEIGHT, WIDTH)
            assert rgb.shape[:2] == depth.shape
            if window.tick():
                done.set()

        sub = session.declare_subscriber(RAW_FRAME_KEY, zenoh.handlers.Callback(on_sample))
        proc = children.start(publisher_main, endpoint, "raw", stop, sent, stop=stop)
        try:
            if not done.wait(FRAME_TIMEOUT_S):
                log("raw frames: the window did not complete in time")
        finally:
            children.stop(proc, stop)
            sub.undeclare()
        result = window.result or FrameResult()
        result.arrived = result.decoded  # every sample Zenoh hands over is decoded in the callback
        return result
    finally:
        session.close()


# --- 3. codec ----------------------------------------------------------------------------------------
@dataclass
class CodecResult:
    roundtrip_ms: float
    encode_ms: float
    decode_ms: float
    raw_ms: float


def bench_codec() -> CodecResult:
    rgb, depth, intrinsics = frame_arrays()
    frame = make_frame(rgb, depth, intrinsics, 0)
    payload = encode(frame)

    def roundtrip() -> None:
        decode(encode(frame), RgbdFrame)

    def raw_roundtrip() -> None:
        data = rgb.tobytes() + depth.tobytes()
        np.frombuffer(data, np.uint8, count=RGB_BYTES).reshape(HEIGHT, WIDTH, 3)
        np.frombuffer(data, np.float32, offset=RGB_BYTES).reshape(HEIGHT, WIDTH)

    for _ in range(20):  # warm caches and pydantic's lazily built serialisers
        roundtrip()
        raw_roundtrip()
    return CodecResult(roundtrip_ms=median_ms(roundtrip, CODEC_ITERS),
                       encode_ms=median_ms(lambda: encode(frame), CODEC_ITERS),
                       decode_ms=median_ms(lambda: decode(payload, RgbdFrame), CODEC_ITERS),
                       raw_ms=median_ms(raw_roundtrip, CODEC_ITERS))


# --- report ------------------------------------------------------------------------------------------
def report(rtt: RttResult, typed_frames: FrameResult, raw_frames: FrameResult, codec: CodecResult) -> dict:
    p50, p99 = percentile_ms(rtt.typed_ns, 50), percentile_ms(rtt.typed_ns, 99)
    raw_p50, raw_p99 = percentile_ms(rtt.raw_ns, 50), percentile_ms(rtt.raw_ns, 99)
    ratio = p50 / raw_p50
    fps, raw_fps = typed_frames.decoded_per_s, raw_frames.decoded_per_s
    fps_ratio = fps / raw_fps if raw_fps else 0.0
    passed = {
        "rtt_ratio": ratio <= TARGET_RTT_RATIO,
        "rtt_p99": p99 < TARGET_RTT_P99_MS,
        "frames_per_s": fps >= TARGET_FPS,
        "frames_ratio": fps_ratio >= TARGET_FPS_RATIO,
        "codec": codec.roundtrip_ms < TARGET_CODEC_MS,
    }

    def verdict(key: str) -> str:
        return "PASS" if passed[key] else "FAIL"

    rows = [
        ("metric", "typed", "raw", "target", "result"),
        ("rtt p50 (ms)", f"{p50:.3f}", f"{raw_p50:.3f}", "", ""),
        ("rtt p50 ratio typed/raw", f"{ratio:.2f}x", "1.00x", f"<= {TARGET_RTT_RATIO}x", verdict("rtt_ratio")),
        ("rtt p99 (ms)", f"{p99:.3f}", f"{raw_p99:.3f}", f"< {TARGET_RTT_P99_MS} ms", verdict("rtt_p99")),
        ("frames decoded /s (640x480 RGB-D)", f"{fps:.0f}", f"{raw_fps:.0f}", f">= {TARGET_FPS:.0f}/s",
         verdict("frames_per_s")),
        ("frames ratio typed/raw", f"{fps_ratio:.2f}x", "1.00x", f">= {TARGET_FPS_RATIO}x", verdict("frames_ratio")),
        ("  published /s during window", f"{typed_frames.published_per_s:.0f}",
         f"{raw_frames.published_per_s:.0f}", "", "info"),
        ("  handed over by Zenoh in window", f"{typed_frames.arrived}", f"{raw_frames.arrived}", "", "info"),
        # raw here: tobytes() + np.frombuffer, the same work the raw subscriber and publisher do.
        ("codec encode+decode (ms, median)", f"{codec.roundtrip_ms:.3f}", f"{codec.raw_ms:.3f}",
         f"< {TARGET_CODEC_MS} ms", verdict("codec")),
        ("  encode / decode (ms)", f"{codec.encode_ms:.3f} / {codec.decode_ms:.3f}", "", "", "info"),
    ]
    note = (f"(rtt: {len(rtt.typed_ns)} typed + {len(rtt.raw_ns)} raw sequential calls; frames: "
            f"{FRAME_WINDOW_S:g} s window after {FRAME_WARMUP_S:g} s warm-up; codec: {CODEC_ITERS} iterations)")
    print(results.format_table(rows))
    print(note)
    figures = {
        "rtt_p50_ms": round(p50, 4),
        "rtt_p99_ms": round(p99, 4),
        "raw_rtt_p50_ms": round(raw_p50, 4),
        "raw_rtt_p99_ms": round(raw_p99, 4),
        "rtt_ratio": round(ratio, 3),
        "frames_per_s": round(fps, 1),
        "raw_frames_per_s": round(raw_fps, 1),
        "frames_ratio": round(fps_ratio, 3),
        "published_per_s": round(typed_frames.published_per_s, 1),
        "raw_published_per_s": round(raw_frames.published_per_s, 1),
        "codec_ms": round(codec.roundtrip_ms, 4),
        "codec_encode_ms": round(codec.encode_ms, 4),
        "codec_decode_ms": round(codec.decode_ms, 4),
        "raw_codec_ms": round(codec.raw_ms, 4),
        "passed": passed,
    }
    results.save("bus", rows, figures, note)
    return figures


def main() -> int:
    started = time.monotonic()
    log("codec")
    codec = bench_codec()  # first, while no other process competes for the CPU

    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    children = ChildGroup()
    try:
        children.start(router_main, endpoint)
        wait_port(port, READY_TIMEOUT_S)

        log("request/reply")
        ready, stop = children.ctx.Event(), children.ctx.Event()
        server = children.start(rtt_server_main, endpoint, ready, stop, stop=stop)
        if not ready.wait(READY_TIMEOUT_S):
            raise RuntimeError("rtt server did not come up")
        rtt = run_loop(bench_rtt(endpoint))
        children.stop(server, stop)

        log("frames: typed")
        typed_frames = run_loop(bench_frames_typed(endpoint, children))
        log("frames: raw")
        raw_frames = bench_frames_raw(endpoint, children)
    finally:
        children.stop_all()

    figures = report(rtt, typed_frames, raw_frames, codec)
    figures["wall_s"] = round(time.monotonic() - started, 1)
    assert "torch" not in sys.modules, "the benchmark must stay torch-free"
    print(json.dumps(figures), flush=True)
    return 0  # a missed target shows as FAIL in the table and in "passed"; it is a figure, not an error


if __name__ == "__main__":
    sys.exit(main())

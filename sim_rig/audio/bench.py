"""Physics checks and CPU cost of the contact-audio synthesiser: `python -m sim_rig.audio.bench`.

Prints the spectral centroid of hard vs soft contacts, the layer tone vs scraping speed, the pouring
pitch vs fill level, and the CPU time per second of audio of typical event streams, pulled per
control step as the rig does. The last line is one JSON object.
"""

from __future__ import annotations

import json
import time

import numpy as np

from sim_rig.audio.events import AirColumn, ContactEvent
from sim_rig.audio.features import dominant_frequency, spectral_centroid
from sim_rig.audio.synth import ContactAudio, render

FS = 44100


def _impacts(seconds: float) -> list[ContactEvent]:
    return [ContactEvent(0.2 * i + 0.013, "impact", "pla" if i % 2 else "sponge", normal_speed_mps=0.1,
                         partner="pla") for i in range(int(seconds / 0.2))]


def _scrape(seconds: float, step: float, speed: float = 0.05, material: str = "pla") -> list[ContactEvent]:
    return [ContactEvent(step * i, "scrape", material, normal_force_n=5.0, slip_speed_mps=speed, duration_s=step,
                         track="peg") for i in range(int(round(seconds / step)))]


def _pour(seconds: float, step: float, fill_rate: float = 0.003, fill0: float = 0.0) -> list[ContactEvent]:
    return [ContactEvent(step * i, "bead", "paper_cup", normal_speed_mps=1.0, mass_kg=1e-4, radius_m=2e-3,
                         duration_s=step, rate_hz=300.0, air=AirColumn(fill_m=fill0 + fill_rate * step * i),
                         partner="glass") for i in range(int(round(seconds / step)))]


def cpu_ms_per_audio_s(events: list[ContactEvent], seconds: float, chunk: int, repeats: int = 3) -> float:
    """Best-of CPU time (ms) per second of audio, adding each event just before its time."""
    events = sorted(events, key=lambda e: e.time_s)
    n = int(seconds * FS)
    best = float("inf")
    for _ in range(repeats):
        start = time.process_time()
        synth, k, clock = ContactAudio(seed=1), 0, 0
        while clock < n:
            m = min(chunk, n - clock)
            while k < len(events) and events[k].time_s * FS < clock + m:
                synth.add(events[k])
                k += 1
            synth.read(m)
            clock += m
        best = min(best, time.process_time() - start)
    return best / seconds * 1e3


def main() -> None:
    result: dict[str, object] = {}
    for label, noise in (("impact_centroid_hz", None), ("impact_centroid_with_noise_hz", -90.0)):
        result[label] = {m: spectral_centroid(render([ContactEvent(0.01, "impact", m, normal_speed_mps=0.1,
                                                                   partner="pla")], 0.3, seed=1,
                                                     noise_floor_db=noise), FS) for m in ("pla", "sponge")}
    result["scrape_centroid_hz"] = {m: spectral_centroid(render(_scrape(1.0, 0.01, material=m), 1.0, seed=1), FS)
                                    for m in ("pla", "sponge")}
    result["layer_tone_hz"] = {f"{v * 1e3:g}mm/s": dominant_frequency(render(_scrape(1.0, 0.01, v), 1.0)[4410:], FS,
                                                                      80.0, 1000.0) for v in (0.03, 0.05, 0.1)}
    pitch = {}
    for fill in (0.0, 0.02, 0.04, 0.06, 0.08):
        y = render(_pour(1.0, 0.01, fill_rate=0.0, fill0=fill), 1.0, seed=3)
        pitch[f"{fill * 1e3:g}mm"] = dominant_frequency(y, FS, 200.0, 5000.0, smooth_hz=50.0)
    result["pour_pitch_hz"] = pitch
    cost = {}
    for step in (0.1, 0.01):
        chunk = int(round(step * FS))
        scenes = {"silence": [], "impacts_5_per_s": _impacts(5.0), "scrape": _scrape(5.0, step),
                  "pour_300_beads_per_s": _pour(5.0, step)}
        scenes["all_three"] = [e for s in scenes.values() for e in s]
        for name, events in scenes.items():
            cost[f"{name}@{step * 1e3:g}ms"] = cpu_ms_per_audio_s(events, 5.0, chunk)
    result["cpu_ms_per_audio_s"] = cost
    for key, value in result.items():
        if isinstance(value, dict):
            print(f"{key}: " + ", ".join(f"{k}={v:.1f}" for k, v in value.items()))
    print(json.dumps({k: ({kk: round(float(vv), 2) for kk, vv in v.items()} if isinstance(v, dict) else v)
                      for k, v in result.items()}))


if __name__ == "__main__":
    np.seterr(over="raise", invalid="raise")  # an overflow in the recursion would be a bug
    main()

"""MULSA tasks on the rig: do the senses carry what the tasks need, and how fast do expert episodes run?

    python -m benchmarks.mulsa_tasks [--per-base 2] [--pours 1]   # docs/results/mulsa_tasks.md + .json
    python -m benchmarks.mulsa_tasks --arm-stiffness 0.3          # the compliant arm: mulsa_tasks_arm0.3.md

Packing, per base: the spectral centroid of what peg–bump contact adds to the base microphone (power
spectrum of the contact steps less that of free motion; hard vs soft slope must differ clearly), the
left pad's gel shear on bump contact vs free motion (change from the episode's first frame), expert
success and wall time per episode; the signed pad shear at first contact (the one tactile cue that tells
the back bump from the left one); and the peak wrist force when the expert reacts one step late (how
much reaction margin the arm's force limit leaves a policy). Pouring: pour error per start weight
(60/100 g; 110/120 g with the fixed cup shifted 7.5 mm as in the test condition), the cup microphone's
air-column pitch per fill bin (must rise), wall time per episode. Wall times are for the recorded
configuration (96×128 images and tactile, 44.1 kHz audio: the "fast mode" datasets use).
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from services.arm.settings import ArmSettings
from services.core import reports as results
from services.mulsa.actions import packing_label
from sim_rig.audio.events import air_column_hz
from sim_rig.audio.features import dominant_frequency, stft_power
from sim_rig.tasks import task_config
from sim_rig.tasks.packing import BASE_KINDS, PackingExpert, PackingTask
from sim_rig.tasks.pouring import PouringExpert, PouringTask
from sim_rig.tasks.pouring.cups import FIXED_CUP

RATE = 44100
TARGET_PACKING_S, TARGET_POURING_S, TARGET_SUCCESS, TARGET_POUR_G = 60.0, 120.0, 0.98, 0.5


PUSH_DOWN = packing_label(1, 1, 0)


def packing_episode(kind: str, seed: int, late_steps: int = 0, arm_stiffness: float = 1.0) -> dict:
    """One expert episode; with `late_steps` the expert keeps pushing down that many steps after the first
    touch before it reacts (a policy that notices the contact late)."""
    t0 = time.perf_counter()
    task = PackingTask(kind, seed, task_config("packing", arm_stiffness))
    first = task.reset()
    expert = PackingExpert(task)
    contact_audio, free_audio, contact_shear, free_shear = [], [], [], []
    first_contact_shear, peak_force, late = None, 0.0, late_steps
    while True:
        action = expert.act()
        if expert.touched and late > 0:
            action, late = PUSH_DOWN, late - 1
        result = task.step(action)
        obs = result.observation
        peak_force = max(peak_force, float(np.linalg.norm(task.rig.held_wrench()[0])))
        change = float(np.linalg.norm(obs.shear_mm - first.shear_mm))
        if result.info["bump_force_n"] > 0.3:
            contact_audio.append(obs.audio[1])
            contact_shear.append(change)
            if first_contact_shear is None:
                first_contact_shear = obs.shear_mm - first.shear_mm
        elif not expert.touched:
            free_audio.append(obs.audio[1])
            free_shear.append(change)
        if result.done:
            break
    task.close()
    return {"success": bool(result.success), "seconds": time.perf_counter() - t0, "steps": task.steps,
            "contact_audio": contact_audio, "free_audio": free_audio, "contact_shear": contact_shear,
            "free_shear": free_shear, "first_contact_shear_mm": first_contact_shear, "peak_force_n": peak_force}


def contact_centroid(contact: list[np.ndarray], free: list[np.ndarray], n_fft: int = 2048,
                     band: tuple[float, float] = (20.0, 8000.0)) -> tuple[float, float]:
    """(centroid Hz, level dB) of what contact adds over the microphone's noise floor.

    Per frequency bin, the contact steps' mean power over free motion's, in dB less 3 dB (clipped at 0),
    is the weight; the centroid is taken over the band the policy hears (16 kHz audio: up to 8 kHz). So
    it reads where contact makes the log-mel spectrogram light up. A plain energy centroid says little
    here: a near-silent sponge contact reads as the white noise floor (~11 kHz), and on PLA the
    quasi-static push of the arm (< 100 Hz) outweighs the ring. The level is the total power ratio.
    """
    def mean_power(chunks: list[np.ndarray]) -> np.ndarray:
        return stft_power(np.concatenate(chunks), n_fft, n_fft // 4).mean(axis=0)

    pc, pn = mean_power(contact), mean_power(free)
    freqs = np.fft.rfftfreq(n_fft, 1.0 / RATE)
    keep = (freqs >= band[0]) & (freqs <= band[1])
    # a bin counts by how far it rises over the floor, beyond the 3 dB the averaged floor itself wobbles
    excess_db = np.clip(10 * np.log10((pc[keep] + 1e-30) / (pn[keep] + 1e-30)) - 3.0, 0.0, None)
    total = float(excess_db.sum())
    level_db = float(10 * np.log10(pc.sum() / max(float(pn.sum()), 1e-30)))
    return (float((freqs[keep] * excess_db).sum() / total) if total > 0 else 0.0), level_db


def pouring_episode(start: str, seed: int, shift_m: float = 0.0, arm_stiffness: float = 1.0) -> dict:
    t0 = time.perf_counter()
    task = PouringTask.from_variant(start, seed, task_config("pouring", arm_stiffness, cup_shift_m=shift_m))
    obs = task.reset()
    expert = PouringExpert(task)
    chunks, fills, held, shear = [], [], [], []
    while True:
        result = task.step(expert.act())
        obs = result.observation
        if obs.extra["flow_beads"] > 0:
            chunks.append(obs.audio[1])
            fills.append(task.fixed_fill_m())
        held.append(obs.extra["held_g"])
        shear.append(float(np.linalg.norm(obs.shear_mm)))
        if result.done:
            break
    task.close()
    return {"error_g": task.landed_g() - task.config.target_g, "success": bool(result.success),
            "seconds": time.perf_counter() - t0, "steps": task.steps, "chunks": chunks, "fills": fills,
            "held": held, "shear": shear}


def pitch_by_fill(episode: dict, bins: int = 4) -> list[tuple[float, float, float]]:
    """(mean fill mm, measured pitch Hz, air-column formula Hz, strongest peak Hz) for equal-count bins of
    the flowing steps once a pile covers the floor (fill > 2 % of the cup: the synthesiser's switch from
    beads striking the bare floor to beads landing on beads).

    The cup's wall rings too: its lowest mode (paper_cup, 500 Hz at 10 cm → ~770 Hz for this 6.5 cm cup)
    is a fixed line that some steps' clicks make the strongest peak. The air-column pitch is read as the
    peak between 0.85× and 1.5× the *empty* cup's resonance (fixed by the geometry, the same band for
    every bin); the strongest peak over 200 Hz–5 kHz is returned beside it.
    """
    fills = np.array(episode["fills"])
    piled = np.flatnonzero(fills > 0.02 * FIXED_CUP.height_m)
    empty = air_column_hz(FIXED_CUP.height_m, FIXED_CUP.inner_radius_m)
    out = []
    for part in np.array_split(piled, bins):
        audio = np.concatenate([episode["chunks"][i] for i in part])
        fill = float(fills[part].mean())
        pitch = dominant_frequency(audio, RATE, fmin=0.85 * empty, fmax=1.5 * empty, smooth_hz=50.0)
        strongest = dominant_frequency(audio, RATE, fmin=200.0, fmax=5000.0, smooth_hz=50.0)
        out.append((fill * 1000, pitch, air_column_hz(FIXED_CUP.height_m - fill, FIXED_CUP.inner_radius_m),
                    strongest))
    return out


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--per-base", type=int, default=2, help="packing episodes per base")
    parser.add_argument("--pours", type=int, default=1, help="pouring episodes per start weight")
    parser.add_argument("--arm-stiffness", type=float, default=1.0, help="scale on the arm's servo stiffness")
    args = parser.parse_args()
    soft = args.arm_stiffness

    rows = [("metric", "measured", "target", "result")]
    figures: dict = {"expert_success": {}, "contact_centroid_hz": {}, "shear_contact_mm": {}, "shear_free_mm": {}}
    pack_seconds = []
    for kind in BASE_KINDS:
        eps = [packing_episode(kind, seed, arm_stiffness=soft) for seed in range(args.per_base)]
        success = sum(e["success"] for e in eps) / len(eps)
        centroid, level = contact_centroid([c for e in eps for c in e["contact_audio"]],
                                           [c for e in eps for c in e["free_audio"]])
        contact = float(np.mean([s for e in eps for s in e["contact_shear"]] or [0.0]))
        free = float(np.mean([s for e in eps for s in e["free_shear"]] or [0.0]))
        pack_seconds += [e["seconds"] for e in eps]
        figures["expert_success"][kind] = success
        figures["contact_centroid_hz"][kind] = round(centroid, 1)
        figures.setdefault("contact_level_db_over_floor", {})[kind] = round(level, 1)
        figures["shear_contact_mm"][kind] = round(contact, 4)
        figures["shear_free_mm"][kind] = round(free, 4)
        rows.append((f"packing {kind}: expert success ({len(eps)} episodes)", f"{success:.2f}",
                     f">= {TARGET_SUCCESS}", "PASS" if success >= TARGET_SUCCESS else "FAIL"))
        rows.append(("  contact audio: centroid (Hz), level over the noise floor (dB)", f"{centroid:.0f}, {level:.1f}",
                     "", "info"))
        rows.append(("  pad shear change: bump contact / free motion (mm)", f"{contact:.3f} / {free:.3f}",
                     "contact > free", "PASS" if contact > free else "FAIL"))
        firsts = np.array([e["first_contact_shear_mm"] for e in eps if e["first_contact_shear_mm"] is not None])
        figures.setdefault("first_contact_shear_um", {})[kind] = [[round(float(v), 1) for v in f * 1e3] for f in firsts]
        rows.append(("  pad shear at first contact, x / y per episode (µm)",
                     ", ".join(f"{f[0] * 1e3:+.0f} / {f[1] * 1e3:+.0f}" for f in firsts), "", "info"))
        if kind != "soft_slanted":  # the soft slope's expert never reacts: it pushes through
            limit = ArmSettings().max_force_n
            on_time = max(e["peak_force_n"] for e in eps)
            late = max(packing_episode(kind, seed, 1, soft)["peak_force_n"] for seed in range(args.per_base))
            figures.setdefault("peak_wrist_force_n", {})[kind] = {"on_time": round(on_time, 1),
                                                                 "one_step_late": round(late, 1)}
            rows.append((f"  peak wrist force, expert on time / one step late (N; arm limit {limit:g})",
                         f"{on_time:.1f} / {late:.1f}", "", "info"))
    ratio = figures["contact_centroid_hz"]["hard_slanted"] / max(figures["contact_centroid_hz"]["soft_slanted"], 1.0)
    figures["hard_soft_centroid_ratio"] = round(ratio, 2)
    rows.append(("hard / soft slope contact centroid", f"{ratio:.1f}x", ">= 2x", "PASS" if ratio >= 2 else "FAIL"))

    pours = {start: [pouring_episode(start, seed, arm_stiffness=soft) for seed in range(args.pours)]
             for start in ("60", "100")}
    tests = {start: [pouring_episode(start, seed, 0.0075, soft) for seed in range(args.pours)]
             for start in ("110", "120")}
    errors = [abs(e["error_g"]) for eps in pours.values() for e in eps]
    pour_error = float(np.mean(errors))
    figures["expert_pour_error_g"] = round(pour_error, 3)
    figures["pour_error_g_by_start"] = {s: round(float(np.mean([abs(e["error_g"]) for e in eps])), 3)
                                       for s, eps in {**pours, **tests}.items()}
    for start in {**pours, **tests}:
        note = " (cup shifted 7.5 mm)" if start in tests else ""
        err = figures["pour_error_g_by_start"][start]
        rows.append((f"pouring {start} g{note}: |error| (g)", f"{err:.3f}", f"<= {TARGET_POUR_G}",
                     "PASS" if err <= TARGET_POUR_G else "FAIL"))
    pitch = pitch_by_fill(pours["100"][0])
    figures["pitch_by_fill_60g_start"] = [{"fill_mm": round(f, 2), "pitch_hz": round(p, 1)}
                                          for f, p, _, _ in pitch_by_fill(pours["60"][0])]
    rising = all(b[1] > a[1] for a, b in zip(pitch, pitch[1:], strict=False))
    figures["pitch_by_fill"] = [{"fill_mm": round(f, 2), "pitch_hz": round(p, 1), "formula_hz": round(q, 1),
                                 "strongest_peak_hz": round(w, 1)} for f, p, q, w in pitch]
    figures["pitch_rises_with_fill"] = rising
    rows.append(("cup mic pitch by fill, 100 g start (mm: Hz)", ", ".join(f"{f:.1f}: {p:.0f}" for f, p, _, _ in pitch),
                 "rising", "PASS" if rising else "FAIL"))
    held = pours["100"][0]
    figures["held_shear_mm_start_end"] = [round(held["shear"][0], 4), round(held["shear"][-1], 4)]
    rows.append(("held-cup pad shear, start / end of a 100 g pour (mm)",
                 f"{held['shear'][0]:.4f} / {held['shear'][-1]:.4f}", "changes", "info"))

    pour_seconds = [e["seconds"] for eps in pours.values() for e in eps]
    figures["packing_episode_s"] = round(float(np.mean(pack_seconds)), 2)
    figures["pouring_episode_s"] = round(float(np.mean(pour_seconds)), 2)
    rows.append(("packing wall time per episode (s)", f"{figures['packing_episode_s']:.1f}",
                 f"<= {TARGET_PACKING_S:g}", "PASS" if figures["packing_episode_s"] <= TARGET_PACKING_S else "FAIL"))
    rows.append(("pouring wall time per episode (s)", f"{figures['pouring_episode_s']:.1f}",
                 f"<= {TARGET_POURING_S:g}", "PASS" if figures["pouring_episode_s"] <= TARGET_POURING_S else "FAIL"))
    print(results.format_table(rows))
    figures["arm_stiffness"] = soft
    results.save("mulsa_tasks" if soft == 1.0 else f"mulsa_tasks_arm{soft:g}", rows, figures,
                 f"arm servo stiffness × {soft:g}; 2 shared CPU cores; wall times include building the MuJoCo model"
                 " and rendering the 96×128 table, wrist and tactile streams each step")
    print(json.dumps(figures))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

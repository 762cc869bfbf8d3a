"""Realism report: simulated GelSight presses against the real TactEx frames.

    python -m sim_rig.tactile.realism --out docs/results/tactile_realism

Writes README.md and PNGs into --out and the per-frame figures to <out>.json. Presses are collected
as TactEx collects them: a reference frame, 1 mm steps until the contact rule fires (SSIM ≤ 0.96 and
mean marker displacement ≥ 2 px, services/tactile/metrics.py), then 7 steps of 0.25 mm. The real
frames are read from ../shared (never shipped with the product).
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np

from services.tactile.metrics import detect_markers, is_contact, marker_displacement, ssim_volume
from sim_rig.tactile.config import GelSightConfig, default_config
from sim_rig.tactile.gelsight import GelSightSim, TactilePress
from sim_rig.tactile.shapes import Cylinder, Shape, Sphere

DEFAULT_DATA = Path(__file__).resolve().parents[2].parent / "shared" / "data" / "tactex_gelsight_samples"
COARSE_STEP_MM = 1.0
FINE_STEP_MM = 0.25
FRAMES = 8
MAX_APPROACH_STEPS = 40
SHORE_SWEEP = tuple(range(20, 100, 5))
REAL_SSIM_RANGE = (0.91, 0.96)
REAL_DISPLACEMENT_RANGE = (2.0, 9.0)


@dataclass
class Series:
    """One press sequence: the reference and 8 contact frames with TactEx's two contact metrics."""

    label: str
    key: str = ""  # real sequences: the file stem, e.g. banana_0
    ssim: list[float] = field(default_factory=list)
    displacement_px: list[float] = field(default_factory=list)
    press_mm: list[float] = field(default_factory=list)  # penetration past first touch (simulated only)
    frames: list[np.ndarray] = field(default_factory=list)  # ref first, RGB uint8

    def as_json(self) -> dict:
        out = {"label": self.label, "ssim": self.ssim, "marker_displacement_px": self.displacement_px}
        if self.press_mm:
            out["press_mm"] = self.press_mm
        return out


@dataclass(frozen=True)
class SimObject:
    label: str
    shape: Shape
    shore00: float


# -- real data ------------------------------------------------------------------------------------
def _read_rgb(path: Path) -> np.ndarray:
    image = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if image is None:
        raise FileNotFoundError(path)
    return cv2.cvtColor(image, cv2.COLOR_BGR2RGB)


def real_series(data: Path) -> list[Series]:
    """The recorded sequences: metrics from Data_Overview.csv where recorded, else computed here."""
    recorded: dict[str, Series] = {}
    with open(data / "Data_Overview.csv", newline="") as f:
        for row in csv.DictReader(f):
            if row["SSIM"] == "Reference":
                continue
            key = f"{row['Object']}_{row['Hardness_Level']}"
            s = recorded.setdefault(key, Series(f"real {key}", key))
            s.ssim.append(float(row["SSIM"]))
            s.displacement_px.append(float(row["Marker_Displacement"]))
    series = []
    for ref_path in sorted(data.glob("*_Ref_0.png")):
        key = ref_path.name.removesuffix("_Ref_0.png")
        frames = [_read_rgb(ref_path)] + [_read_rgb(data / f"{key}_Contact{k}_0.png") for k in range(1, FRAMES + 1)]
        s = recorded.get(key) or Series(f"real {key} (metrics computed, not in the CSV)", key)
        if not s.ssim:
            ref_markers = detect_markers(frames[0])
            s.ssim = [ssim_volume(frames[0], f) for f in frames[1:]]
            s.displacement_px = [marker_displacement(ref_markers, detect_markers(f)) for f in frames[1:]]
        s.frames = frames
        series.append(s)
    return series


# -- simulated presses ------------------------------------------------------------------------------
def tactex_press(sim: GelSightSim, shape: Shape, shore00: float, start_gap_mm: float, label: str) -> Series:
    """Reference, 1 mm steps until TactEx's contact rule fires, then 7 × 0.25 mm: 8 contact frames."""
    cfg = sim.config
    ref = sim.reference()
    ref_markers = detect_markers(ref)
    s = Series(label, frames=[ref])
    press = -start_gap_mm
    for _ in range(MAX_APPROACH_STEPS):
        press += COARSE_STEP_MM
        frame = sim.press(shape.gap_map(press, cfg), shore00)
        ssim, disp = _metrics(ref, ref_markers, frame)
        if is_contact(ssim, disp):
            break
    else:
        raise RuntimeError(f"{label}: no contact within {MAX_APPROACH_STEPS} mm")
    _append(s, frame, ssim, disp, press)
    for _ in range(FRAMES - 1):
        press += FINE_STEP_MM
        frame = sim.press(shape.gap_map(press, cfg), shore00)
        _append(s, frame, *_metrics(ref, ref_markers, frame), press)
    return s


def fixed_press(sim: GelSightSim, shape: Shape, shore00: float, first_mm: float = 1.0) -> Series:
    """8 frames at first_mm + 0.25 k past first touch: the same depths for every hardness."""
    ref = sim.reference()
    ref_markers = detect_markers(ref)
    s = Series(f"fixed {shore00:g}", frames=[ref])
    for k in range(FRAMES):
        press = first_mm + FINE_STEP_MM * k
        frame = sim.press(shape.gap_map(press, sim.config), shore00)
        _append(s, frame, *_metrics(ref, ref_markers, frame), press)
    return s


def _metrics(ref: np.ndarray, ref_markers: np.ndarray, frame: TactilePress) -> tuple[float, float]:
    return ssim_volume(ref, frame.image), marker_displacement(ref_markers, detect_markers(frame.image))


def _append(s: Series, frame: TactilePress, ssim: float, disp: float, press: float) -> None:
    s.frames.append(frame.image)
    s.ssim.append(ssim)
    s.displacement_px.append(disp)
    s.press_mm.append(round(press, 4))


def fruit_objects() -> list[SimObject]:
    """Banana-like cylinders (R 18 mm) and lime-like spheres (R 28 mm) in their ripe Shore 00 bands."""
    return [
        SimObject("banana-like, Shore 00 62", Cylinder(18.0), 62.0),
        SimObject("banana-like, Shore 00 72", Cylinder(18.0, yaw_deg=20.0), 72.0),
        SimObject("lime-like, Shore 00 68", Sphere(28.0), 68.0),
        SimObject("lime-like, Shore 00 78", Sphere(28.0, centre_mm=(1.5, -1.0)), 78.0),
    ]


def simulate_fruit(cfg: GelSightConfig, seeds: int) -> list[Series]:
    out = []
    for i, obj in enumerate(fruit_objects()):
        for seed in range(seeds):
            rng = np.random.default_rng(1000 * i + seed)
            sim = GelSightSim(cfg, seed=1000 * i + seed)
            out.append(tactex_press(sim, obj.shape, obj.shore00, float(rng.uniform(0.0, COARSE_STEP_MM)),
                                    f"sim {obj.label} #{seed}"))
    return out


def shore_sweep(cfg: GelSightConfig, seeds: int) -> dict[str, list[dict]]:
    """Frame-1 and frame-8 metrics against hardness at fixed depths (same seeds for every hardness,
    so differences come from the physics, not the noise), plus TactEx's first-contact depth."""
    table: dict[str, list[dict]] = {}
    for name, shape in (("cylinder R18", Cylinder(18.0)), ("sphere R28", Sphere(28.0))):
        rows = []
        for shore in SHORE_SWEEP:
            fixed = [fixed_press(GelSightSim(cfg, seed), shape, shore) for seed in range(seeds)]
            # start heights spread over one coarse step, so the first-contact depth is not a staircase
            probed = [tactex_press(GelSightSim(cfg, seed), shape, shore, (seed + 0.5) / seeds * COARSE_STEP_MM, "")
                      for seed in range(seeds)]
            rows.append({
                "shore00": shore,
                "ssim_frame1": float(np.mean([s.ssim[0] for s in fixed])),
                "ssim_frame8": float(np.mean([s.ssim[-1] for s in fixed])),
                "displacement_frame1_px": float(np.mean([s.displacement_px[0] for s in fixed])),
                "displacement_frame8_px": float(np.mean([s.displacement_px[-1] for s in fixed])),
                "tactex_first_contact_mm": float(np.mean([s.press_mm[0] for s in probed])),
                "tactex_ssim_frame8": float(np.mean([s.ssim[-1] for s in probed])),
                "tactex_displacement_frame8_px": float(np.mean([s.displacement_px[-1] for s in probed])),
            })
        table[name] = rows
    return table


def monotone(values: list[float], increasing: bool, strict: bool = True) -> bool:
    d = np.diff(values) * (1.0 if increasing else -1.0)
    return bool(np.all(d > 0) if strict else np.all(d >= 0))


# -- timing ---------------------------------------------------------------------------------------
def timing(cfg: GelSightConfig, repeats: int = 40) -> dict[str, float]:
    sim = GelSightSim(cfg, 0)
    gaps = [Sphere(28.0).gap_map(1.0 + FINE_STEP_MM * k, cfg) for k in range(FRAMES)]
    sim.press(gaps[-1], 70.0)  # warm up
    t0 = time.perf_counter()
    for i in range(repeats):
        sim.press(gaps[i % FRAMES], 70.0)
    frame_ms = (time.perf_counter() - t0) / repeats * 1e3
    t0 = time.perf_counter()
    for _ in range(5):
        sim.reference()
        for g in gaps:
            sim.press(g, 70.0)
    press_s = (time.perf_counter() - t0) / 5
    ref, frame = sim.reference(), sim.press(gaps[-1], 70.0).image
    ref_markers = detect_markers(ref)
    t0 = time.perf_counter()
    for _ in range(repeats):
        ssim_volume(ref, frame)
        marker_displacement(ref_markers, detect_markers(frame))
    metrics_ms = (time.perf_counter() - t0) / repeats * 1e3
    return {"frame_ms": frame_ms, "press_8_frames_s": press_s, "contact_metrics_ms": metrics_ms}


# -- report ---------------------------------------------------------------------------------------
def _fmt(values: list[float], digits: int) -> str:
    return " | ".join(f"{v:.{digits}f}" for v in values)


def write_report(out: Path, command: str, cfg: GelSightConfig, real: list[Series], sim: list[Series],
                 sweep: dict[str, list[dict]], times: dict[str, float]) -> dict:
    from sim_rig.tactile import report_plots

    out.mkdir(parents=True, exist_ok=True)
    report_plots.frames_figure(out / "frames.png", real, sim)
    report_plots.differences_figure(out / "differences.png", real, sim)
    report_plots.curves_figure(out / "curves.png", real, sim, REAL_SSIM_RANGE, REAL_DISPLACEMENT_RANGE)
    report_plots.shore_figure(out / "shore.png", sweep)

    sim_ssim = np.array([s.ssim for s in sim])
    sim_disp = np.array([s.displacement_px for s in sim])
    real_ssim = np.array([s.ssim for s in real])
    real_disp = np.array([s.displacement_px for s in real])
    checks = {
        "noise_floor_ssim": noise_floor(cfg, real),
        "sim_ssim_range": [float(sim_ssim.min()), float(sim_ssim.max())],
        "sim_displacement_range_px": [float(sim_disp.min()), float(sim_disp.max())],
        "real_ssim_range": [float(real_ssim.min()), float(real_ssim.max())],
        "real_displacement_range_px": [float(real_disp.min()), float(real_disp.max())],
        "sim_inside_target": bool(
            sim_ssim.min() >= REAL_SSIM_RANGE[0] and sim_ssim.max() <= REAL_SSIM_RANGE[1]
            and sim_disp.min() >= REAL_DISPLACEMENT_RANGE[0] and sim_disp.max() <= REAL_DISPLACEMENT_RANGE[1]),
    }
    for name, rows in sweep.items():
        checks[f"monotone {name}"] = {
            key: monotone([r[key] for r in rows], increasing="displacement" in key)
            for key in ("ssim_frame1", "ssim_frame8", "displacement_frame1_px", "displacement_frame8_px")
        }
        # 1 mm steps make this a staircase: non-increasing is what monotone can mean here
        checks[f"monotone {name}"]["tactex_first_contact_mm"] = monotone(
            [r["tactex_first_contact_mm"] for r in rows], increasing=False, strict=False)

    result = {
        "command": command,
        "config": cfg.model_dump(),
        "targets": {"ssim": REAL_SSIM_RANGE, "marker_displacement_px": REAL_DISPLACEMENT_RANGE},
        "real": [s.as_json() for s in real],
        "simulated": [s.as_json() for s in sim],
        "shore_sweep": sweep,
        "checks": checks,
        "timing": {**times, "note": "wall time on the machine that ran the command"},
    }
    (out.parent / f"{out.name}.json").write_text(json.dumps(result, indent=1) + "\n")
    (out / "README.md").write_text(_markdown(command, cfg, real, sim, sweep, checks, times))
    return result


def _table(title: str, series: list[Series], values: str, digits: int) -> list[str]:
    head = "| series | " + " | ".join(f"C{k}" for k in range(1, FRAMES + 1)) + " |\n"
    rule = "|---" * (FRAMES + 1) + "|\n"
    rows = [f"| {s.label} | {_fmt(getattr(s, values), digits)} |\n" for s in series]
    return [f"### {title}\n\n", head, rule, *rows, "\n"]


def _markdown(command: str, cfg: GelSightConfig, real: list[Series], sim: list[Series],
              sweep: dict[str, list[dict]], checks: dict, times: dict[str, float]) -> str:
    m = cfg.markers
    floor = checks["noise_floor_ssim"]
    lines = [
        "# GelSight simulation: realism against the TactEx frames\n\n",
        f"Generated by `{command}` (sim_rig/tactile/realism.py); figures in"
        " `docs/results/tactile_realism.json`. Simulated presses are collected as TactEx collects them:"
        " a reference frame, 1 mm steps until SSIM ≤ 0.96 and marker displacement ≥ 2 px, then 7 steps"
        " of 0.25 mm. SSIM and marker displacement are TactEx's definitions (services/tactile/metrics.py,"
        " which reproduces every value recorded in Data_Overview.csv). Simulated objects: banana-like"
        " cylinders (R 18 mm, Shore 00 62 and 72) and lime-like spheres (R 28 mm, Shore 00 68 and 78),"
        " inside the ripe bands TactEx uses; each pressed from several start heights (#seed).\n\n",
        "## Model (setup A, `default_config()`)\n\n",
        f"- gel: E = {cfg.gel_young_mpa} MPa, ν = {cfg.gel_poisson}, thickness {cfg.gel_thickness_mm} mm;"
        " the gel takes k_gel/(k_gel + k_obj) of the interpenetration (Shore 00 → E by the Hertz inversion"
        f" of the 00 indenter), Gaussian-smoothed with σ = {cfg.gel_thickness_mm / 2} mm, saturated at the"
        " thickness\n",
        "- optics: three coloured Lambertian lights at "
        + ", ".join(f"{li.azimuth_deg:g}°/{li.elevation_deg:g}°" for li in cfg.lights)
        + " (azimuth/elevation) over a tinted, vignetted background with a dark rounded rim\n",
        f"- markers: {m.columns}×{m.rows}, {m.spacing_mm} mm pitch, radius {m.radius_mm} mm, contrast"
        f" {m.contrast}; moved by the imprint convolved with the radial kernel (r/σ)·G_σ, σ ="
        f" {m.dilation_sigma_mm} mm, gain {m.dilation_gain}\n",
        f"- noise: σ = {cfg.noise_sigma} grey levels (R, G, B), {cfg.noise_channel_correlation:g} shared"
        f" between channels, spatially correlated (σ {cfg.noise_blur_px} px), matched to the flat regions of"
        " the real references\n",
        f"- noise floor: SSIM of two unloaded frames {floor['sim']:.4f} simulated, {floor['real']:.4f} between"
        " the real references of two sessions\n\n",
        "## Frames\n\n",
        "Reference and the 8 contact frames, each real sequence followed by a simulated one"
        " (titles: SSIM / mean marker displacement):\n\n",
        "![frames](frames.png)\n\n",
        "Last contact frame minus reference, ×4 around mid-grey:\n\n",
        "![differences](differences.png)\n\n",
        "## Contact metrics per frame\n\n",
        "![curves](curves.png)\n\n",
        *_table("SSIM against the reference", real + sim, "ssim", 4),
        *_table("Mean marker displacement (px)", real + sim, "displacement_px", 2),
        *_table("Simulated penetration past first touch (mm)", sim, "press_mm", 2),
        "### Ranges\n\n",
        f"- real SSIM {checks['real_ssim_range'][0]:.4f}–{checks['real_ssim_range'][1]:.4f}, simulated"
        f" {checks['sim_ssim_range'][0]:.4f}–{checks['sim_ssim_range'][1]:.4f} (target"
        f" {REAL_SSIM_RANGE[0]}–{REAL_SSIM_RANGE[1]})\n",
        f"- real displacement {checks['real_displacement_range_px'][0]:.2f}–"
        f"{checks['real_displacement_range_px'][1]:.2f} px, simulated {checks['sim_displacement_range_px'][0]:.2f}–"
        f"{checks['sim_displacement_range_px'][1]:.2f} px (target {REAL_DISPLACEMENT_RANGE[0]}–"
        f"{REAL_DISPLACEMENT_RANGE[1]} px)\n",
        f"- simulated curves inside the target ranges: **{'yes' if checks['sim_inside_target'] else 'no'}**\n\n",
        "## Hardness\n\n",
        "Frames at fixed depths (1.0 mm past first touch, then +0.25 mm: C8 at 2.75 mm), mean over the"
        " seeds, the same seeds for every hardness so that differences come from the physics; and the depth"
        " at which TactEx's rule first fires (1 mm steps from start heights spread over one step).\n\n",
        "![shore](shore.png)\n\n",
    ]
    for name, rows in sweep.items():
        lines += [
            f"### {name}\n\n",
            "| Shore 00 | SSIM C1 | SSIM C8 | displacement C1 (px) | displacement C8 (px)"
            " | TactEx first contact (mm) |\n",
            "|---|---|---|---|---|---|\n",
            *(f"| {r['shore00']} | {r['ssim_frame1']:.4f} | {r['ssim_frame8']:.4f} | {r['displacement_frame1_px']:.2f}"
              f" | {r['displacement_frame8_px']:.2f} | {r['tactex_first_contact_mm']:.2f} |\n" for r in rows),
            "\nMonotone in Shore 00 (SSIM falling, displacement rising, first-contact depth not rising): "
            + ", ".join(f"{k} {'yes' if v else 'NO'}" for k, v in checks[f"monotone {name}"].items()) + "\n\n",
        ]
    lines += [
        "## Known differences from the real frames\n\n",
        "- The press is purely normal: the real banana frames also show markers sliding one way (the curved"
        " fruit rolls or the arm shears); `press(..., shear_mm=...)` can add that, the report does not.\n",
        "- Fruit skin texture is absent (analytic smooth shapes, and the σ = thickness/2 smoothing of the"
        " recipe would remove it): in the real lime frames much of the SSIM drop comes from the skin's"
        " imprint, in the simulated ones from marker motion, so the simulated limes move their markers more"
        " than real lime_0 does for the same SSIM.\n",
        "- Imprints of small, sharp objects are soft for the same reason: the smoothing spreads them over"
        " about ±2σ.\n\n",
        "## Cost\n\n",
        f"- one 512×512 press frame: {times['frame_ms']:.1f} ms\n",
        f"- reference + 8-frame press (rendering): {times['press_8_frames_s'] * 1e3:.0f} ms\n",
        f"- TactEx contact metrics per frame pair (SSIM + markers): {times['contact_metrics_ms']:.1f} ms\n\n",
        "Measured on the machine that generated this report (2 shared CPU cores).\n",
    ]
    return "".join(lines)


def noise_floor(cfg: GelSightConfig, real: list[Series]) -> dict[str, float]:
    """SSIM of two unloaded frames: simulated (consecutive references) and real (references of two
    sessions of the same fruit, the closest the samples offer)."""
    sim = GelSightSim(cfg, 0)
    refs: dict[str, list[np.ndarray]] = {}
    for s in real:
        refs.setdefault(s.key.split("_")[0], []).append(s.frames[0])
    pairs = [v[:2] for v in refs.values() if len(v) >= 2]
    return {"sim": ssim_volume(sim.reference(), sim.reference()),
            "real": float(np.mean([ssim_volume(a, b) for a, b in pairs]))}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=Path("docs/results/tactile_realism"))
    parser.add_argument("--data", type=Path, default=DEFAULT_DATA, help="folder of the real TactEx samples")
    parser.add_argument("--seeds", type=int, default=3, help="simulated presses per object / per hardness")
    args = parser.parse_args(argv)
    if not (args.data / "Data_Overview.csv").is_file():
        print(f"real samples not found in {args.data} (pass --data)", file=sys.stderr)
        return 2
    command = "python -m sim_rig.tactile.realism " + " ".join(argv if argv is not None else sys.argv[1:])
    cfg = default_config()
    real = real_series(args.data)
    sim = simulate_fruit(cfg, args.seeds)
    sweep = shore_sweep(cfg, args.seeds)
    times = timing(cfg)
    result = write_report(args.out, command.strip(), cfg, real, sim, sweep, times)
    print(json.dumps({"checks": result["checks"], "timing": times}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

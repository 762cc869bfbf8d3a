"""Figures of the tactile realism report (matplotlib, headless)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import cv2
import numpy as np

if TYPE_CHECKING:
    from sim_rig.tactile.realism import Series

_TILE = 144  # px per frame tile (as drawn): enough to see markers move, small enough to commit


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save_photo(fig, path: Path) -> None:
    """Save a figure of camera frames as a 256-colour PNG: a third of the size, no visible loss."""
    from PIL import Image  # matplotlib's own dependency

    fig.savefig(path)
    with Image.open(path) as im:
        quantised = im.convert("RGB").quantize(256, method=Image.Quantize.MEDIANCUT)
    quantised.save(path, optimize=True)


def _tile(image: np.ndarray) -> np.ndarray:
    return cv2.resize(image, (_TILE, _TILE), interpolation=cv2.INTER_AREA)


def _fruit(label: str) -> str:
    return "banana" if "banana" in label else "lime"


def _pick(real: list[Series], sim: list[Series]) -> list[Series]:
    """Rows to show: each real sequence followed by a simulated one of the same fruit (first seeds)."""
    used = {"banana": 0, "lime": 0}
    rows = []
    for r in real:
        fruit = _fruit(r.label)
        firsts = [s for s in sim if _fruit(s.label) == fruit and s.label.endswith("#0")]
        rows += [r, firsts[used[fruit] % len(firsts)]]
        used[fruit] += 1
    return rows


def frames_figure(path: Path, real: list[Series], sim: list[Series]) -> None:
    plt = _pyplot()
    rows = _pick(real, sim)
    cols = len(rows[0].frames)
    fig, axes = plt.subplots(len(rows), cols, figsize=(cols * 1.45, len(rows) * 1.6), dpi=100)
    for i, s in enumerate(rows):
        for j, frame in enumerate(s.frames):
            ax = axes[i, j]
            ax.imshow(_tile(frame))
            ax.set_xticks([])
            ax.set_yticks([])
            if j == 0:
                ax.set_ylabel(s.label.replace(", Shore", "\nShore").replace(" (metrics", "\n(metrics"), fontsize=6)
                ax.set_title("Ref", fontsize=7)
            else:
                ax.set_title(f"C{j}: {s.ssim[j - 1]:.3f} / {s.displacement_px[j - 1]:.1f} px", fontsize=6)
    fig.suptitle("reference and contact frames (title: SSIM / marker displacement)", fontsize=9)
    fig.tight_layout()
    _save_photo(fig, path)
    plt.close(fig)


def differences_figure(path: Path, real: list[Series], sim: list[Series]) -> None:
    plt = _pyplot()
    rows = _pick(real, sim)
    fig, axes = plt.subplots(2, len(rows) // 2, figsize=(len(rows) // 2 * 2.6, 5.6), dpi=100)
    for k, s in enumerate(rows):
        ax = axes[k % 2, k // 2]
        diff = s.frames[-1].astype(np.int16) - s.frames[0].astype(np.int16)
        ax.imshow(np.clip(diff * 4 + 128, 0, 255).astype(np.uint8)[::2, ::2])
        ax.set_title(s.label.replace(", Shore", "\nShore").replace(" (metrics", "\n(metrics"), fontsize=7)
        ax.set_xticks([])
        ax.set_yticks([])
    fig.suptitle("C8 − reference, ×4 (top: real, bottom: simulated)", fontsize=9)
    fig.tight_layout()
    _save_photo(fig, path)
    plt.close(fig)


def curves_figure(path: Path, real: list[Series], sim: list[Series], ssim_range: tuple[float, float],
                  disp_range: tuple[float, float]) -> None:
    plt = _pyplot()
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2), dpi=100)
    k = np.arange(1, len(real[0].ssim) + 1)
    a1.axhspan(*ssim_range, color="0.9", label="target range")
    a2.axhspan(*disp_range, color="0.9", label="target range")
    colours = {"banana": "tab:orange", "lime": "tab:green"}
    for s in real:
        style = dict(color="black", lw=2.0, ls="--" if "computed" in s.label else "-", marker="o", ms=4)
        a1.plot(k, s.ssim, label=s.label, **style)
        a2.plot(k, s.displacement_px, label=s.label, **style)
    seen = set()
    for s in sim:
        fruit = _fruit(s.label)
        name = s.label.rsplit(" #", 1)[0]
        style = dict(color=colours[fruit], lw=1.0, alpha=0.8, ls="-" if "62" in name or "68" in name else ":")
        lab = None if name in seen else name
        seen.add(name)
        a1.plot(k, s.ssim, label=lab, **style)
        a2.plot(k, s.displacement_px, label=lab, **style)
    a1.set(xlabel="contact frame", ylabel="SSIM vs reference (3×3×3 volume)", title="SSIM")
    a2.set(xlabel="contact frame", ylabel="mean marker displacement (px)", title="marker displacement")
    a2.legend(fontsize=6, loc="upper left")
    for a in (a1, a2):
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def shore_figure(path: Path, sweep: dict[str, list[dict]]) -> None:
    plt = _pyplot()
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(13, 3.8), dpi=100)
    for (name, rows), colour in zip(sweep.items(), ("tab:orange", "tab:green"), strict=False):
        shore = [r["shore00"] for r in rows]
        a1.plot(shore, [r["ssim_frame1"] for r in rows], color=colour, ls=":", marker=".", label=f"{name} C1")
        a1.plot(shore, [r["ssim_frame8"] for r in rows], color=colour, marker="o", ms=3, label=f"{name} C8")
        a2.plot(shore, [r["displacement_frame1_px"] for r in rows], color=colour, ls=":", marker=".",
                label=f"{name} C1")
        a2.plot(shore, [r["displacement_frame8_px"] for r in rows], color=colour, marker="o", ms=3,
                label=f"{name} C8")
        a3.plot(shore, [r["tactex_first_contact_mm"] for r in rows], color=colour, marker="o", ms=3, label=name)
    a1.set(xlabel="Shore 00", ylabel="SSIM", title="SSIM at fixed depths")
    a2.set(xlabel="Shore 00", ylabel="px", title="marker displacement at fixed depths")
    a3.set(xlabel="Shore 00", ylabel="mm past first touch", title="depth where TactEx's rule fires")
    for a in (a1, a2, a3):
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)

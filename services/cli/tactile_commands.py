"""`tactex tactile ...`: tactile tools on image files."""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import typer

app = typer.Typer(help="Tactile tools.", no_args_is_help=True)


def _read_rgb(path: Path):  # noqa: ANN202 - np.ndarray
    image = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if image is None:
        raise typer.BadParameter(f"cannot read an image from {path}")
    return cv2.cvtColor(image, cv2.COLOR_BGR2RGB)


@app.command("contact-metrics")
def contact_metrics(reference: Path, frames: list[Path]) -> None:
    """TactEx's contact metrics of each FRAME against REFERENCE: one JSON object per line."""
    from services.tactile.contact import measure
    from services.tactile.metrics import detect_markers

    ref = _read_rgb(reference)
    ref_markers = detect_markers(ref)
    for frame in frames:
        result = measure(ref, _read_rgb(frame), ref_markers)
        print(json.dumps({"ssim": result.ssim, "marker_displacement_px": result.marker_displacement_px,
                          "in_contact": result.in_contact}))

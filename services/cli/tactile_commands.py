"""`tactex tactile ...`: tactile tools on image files."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated

import typer

app = typer.Typer(help="Tactile tools.", no_args_is_help=True)


def _read_rgb(path: Path):  # noqa: ANN202 - np.ndarray
    from services.tactile.press_folder import PressFolderError, read_rgb

    try:
        return read_rgb(path)
    except PressFolderError as exc:
        raise typer.BadParameter(str(exc)) from exc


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


@app.command()
def predict(
    folder: Annotated[Path, typer.Argument(help="a folder with a reference and 8 press frames per sequence")],
    model: Annotated[Path | None, typer.Option("--model", help="model folder; default: the shipped model")] = None,
    samples: Annotated[int, typer.Option("--samples", min=1, help="MC-dropout passes for the uncertainty")] = 16,
) -> None:
    """Shore 00 hardness of every press sequence in FOLDER (TactEx's file names, or one *ref* image and 8
    frames): a table, then one JSON object per sequence."""
    from services.tactile.hardness.predictor import HardnessPredictor, PressShapeError
    from services.tactile.press_folder import PressFolderError, find_presses

    try:
        presses = find_presses(folder)
        predictor = HardnessPredictor.default() if model is None else HardnessPredictor.load(model)
        rows = []
        for press in presses:
            reference, frames = press.load()
            shore, std = predictor.predict(reference, frames, samples=samples)
            rows.append({"sequence": press.name, "shore00": round(float(shore), 2), "uncertainty": round(float(std), 2),
                         "model_id": predictor.model_id})
    except (PressFolderError, PressShapeError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        raise typer.Exit(2) from exc
    print(f"{'sequence':<24} {'Shore 00':>9} {'± (1σ)':>7}")
    for row in rows:
        print(f"{row['sequence']:<24} {row['shore00']:>9.1f} {row['uncertainty']:>7.1f}")
    for row in rows:
        print(json.dumps(row))

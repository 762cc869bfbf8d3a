"""The calibration result as a `schemas.base.Transform` (parent "base", child "camera_<name>") on disk."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from schemas.base import Transform
from services.calibration.geometry import make, project_rotation
from services.calibration.handeye import HandEyeResult

PARENT = "base"


def to_transform(result: HandEyeResult, camera: str = "table") -> Transform:
    """base_T_camera with the median per-pose residuals."""
    return Transform(parent=PARENT, child=f"camera_{camera}", matrix=result.base_T_camera.tolist(),
                     residual_rotation_deg=round(result.residuals.median_rotation_deg, 6),
                     residual_translation_mm=round(result.residuals.median_translation_mm, 6))


def matrix(transform: Transform) -> np.ndarray:
    """The 4×4 of a Transform, its rotation re-orthonormalised (JSON keeps ~17 digits, not SO(3))."""
    m = np.array(transform.matrix, dtype=float)
    return make(project_rotation(m[:3, :3]), m[:3, 3])


def save_transform(transform: Transform, path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(json.dumps(transform.model_dump(mode="json"), indent=2) + "\n")
    tmp.replace(path)  # atomic: a reader never sees half a file
    return path


def load_transform(path: str | Path) -> Transform:
    return Transform.model_validate_json(Path(path).read_text())

"""Hardness inference for the tactile service: a press sequence in, Shore 00 + uncertainty out.

The model is loaded once, when the service starts; a request only checks its press against what the
model takes and runs it off the event loop. Shape and dtype problems are the caller's (BadRequest).
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from schemas.arm import PressSequence
from schemas.hardness import HardnessRequest, HardnessResult
from services.core import BadRequest, NotFound
from services.tactile.hardness.predictor import HardnessPredictor, PressShapeError


def press_arrays(press: PressSequence) -> tuple[np.ndarray, np.ndarray]:
    """(reference H×W×3, frames N×H×W×3) of a press, or BadRequest when its frames do not stack."""
    reference = press.reference.frame.image
    shapes = {f.frame.image.shape for f in press.frames}
    if len(shapes) > 1 or (shapes and reference.shape not in shapes):
        raise BadRequest("the press frames and the reference differ in size",
                         details={"reference": list(reference.shape), "frames": sorted(map(list, shapes))})
    frames = np.stack([f.frame.image for f in press.frames]) if press.frames else np.zeros((0, *reference.shape),
                                                                                           np.uint8)
    return reference, frames


class HardnessEstimator:
    """One loaded hardness model, answering HARDNESS requests."""

    def __init__(self, predictor: HardnessPredictor, mc_samples: int) -> None:
        self.predictor = predictor
        self.mc_samples = mc_samples

    @classmethod
    def load(cls, model_dir: Path | None, mc_samples: int, mirror: bool | None = None) -> HardnessEstimator:
        predictor = (HardnessPredictor.default(mirror) if model_dir is None
                     else HardnessPredictor.load(model_dir, mirror=mirror))
        return cls(predictor, mc_samples)

    @property
    def model_id(self) -> str:
        return self.predictor.model_id

    def estimate(self, request: HardnessRequest) -> HardnessResult:
        if request.model_id not in (None, self.model_id):
            raise NotFound(f"model {request.model_id!r} is not loaded; this service runs {self.model_id!r}",
                           details={"loaded": self.model_id})
        reference, frames = press_arrays(request.press)
        start = time.perf_counter()
        try:
            shore, std = self.predictor.predict(reference, frames, samples=self.mc_samples)
        except PressShapeError as exc:
            raise BadRequest(str(exc), details={"frames": int(frames.shape[0]), "shape": list(reference.shape),
                                                "expected_frames": self.predictor.press_frames}) from exc
        return HardnessResult(shore00=float(shore), uncertainty=float(std), model_id=self.model_id,
                              inference_ms=(time.perf_counter() - start) * 1000)

"""Hardness estimation (TactEx §2.2): models by name, inputs, training, evaluation and the predictor."""

from services.tactile.hardness.models import ARCHITECTURES, CPU_DEFAULT, build_model
from services.tactile.hardness.predictor import HardnessPredictor, PressShapeError

__all__ = ["ARCHITECTURES", "CPU_DEFAULT", "HardnessPredictor", "PressShapeError", "build_model"]

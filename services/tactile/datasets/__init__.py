"""Hardness datasets generated on the simulated rig: format, generators, loader and model inputs."""

from services.tactile.datasets.dataset import DatasetIndex, Row
from services.tactile.datasets.generators import GENERATORS, PressSpec
from services.tactile.datasets.inputs import difference_frames
from services.tactile.datasets.runner import GenerateResult, generate
from services.tactile.datasets.storage import STORED_SIZE, load_press

__all__ = ["GENERATORS", "STORED_SIZE", "DatasetIndex", "GenerateResult", "PressSpec", "Row", "difference_frames",
           "generate", "load_press"]

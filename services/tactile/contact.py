"""Contact against a reference frame, by TactEx's rule, with the reference's markers found once."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from services.tactile.metrics import detect_markers, is_contact, marker_displacement, ssim_volume


@dataclass(frozen=True)
class ContactMetrics:
    ssim: float
    marker_displacement_px: float
    in_contact: bool


def measure(reference: np.ndarray, frame: np.ndarray, reference_markers: np.ndarray | None = None) -> ContactMetrics:
    """SSIM and marker displacement of `frame` against `reference` (markers of the reference may be given)."""
    markers = detect_markers(reference) if reference_markers is None else reference_markers
    ssim = ssim_volume(reference, frame)
    displacement = marker_displacement(markers, detect_markers(frame))
    # No matched markers (NaN) cannot show contact: the rule needs both cues.
    contact = bool(np.isfinite(displacement)) and is_contact(ssim, displacement)
    return ContactMetrics(ssim, displacement, contact)


class ContactDetector:
    """Holds one sensor's reference; judges each new frame against it.

    The reference and its markers are one value, replaced whole: a frame judged on a worker thread while a
    new reference is set is judged against the old pair or the new one, never a mix."""

    def __init__(self) -> None:
        self._reference: tuple[np.ndarray, np.ndarray] | None = None  # (image, its markers)

    @property
    def reference(self) -> np.ndarray | None:
        return None if self._reference is None else self._reference[0]

    def set_reference(self, image: np.ndarray) -> int:
        """Returns the number of markers found in the reference."""
        image = np.ascontiguousarray(image)
        markers = detect_markers(image)
        self._reference = (image, markers)
        return len(markers)

    def evaluate(self, image: np.ndarray) -> ContactMetrics | None:
        """None until a reference is set."""
        reference = self._reference
        if reference is None:
            return None
        return measure(reference[0], image, reference[1])

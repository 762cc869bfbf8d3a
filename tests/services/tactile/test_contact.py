"""ContactDetector: judges frames against the reference set last (image and markers replaced together)."""

from __future__ import annotations

import pytest

from services.tactile.contact import ContactDetector
from sim_rig.tactile import GelSightSim, default_config


def test_frames_are_judged_against_the_reference_set_last() -> None:
    sim = GelSightSim(default_config(), seed=0)
    first, second = sim.reference(), sim.reference()  # two unloaded frames, different noise
    detector = ContactDetector()
    assert detector.reference is None and detector.evaluate(first) is None
    assert detector.set_reference(first) > 0
    assert detector.evaluate(first).ssim == pytest.approx(1.0)
    detector.set_reference(second)
    assert detector.reference is not None and (detector.reference == second).all()
    assert detector.evaluate(second).ssim == pytest.approx(1.0)
    assert detector.evaluate(first).ssim < 1.0 and not detector.evaluate(first).in_contact

"""The held-out evaluation on two scenes with the oracle backend: exact masks grade as exact."""

from __future__ import annotations

import pytest

from services.segmentation.evaluation import EvalConfig, run_evaluation, summary


@pytest.mark.slow
def test_the_oracle_grades_exact_and_places_objects_near_their_origin() -> None:
    result, tactex = run_evaluation(EvalConfig(backends=("oracle",), scenes=2))
    assert (result.backend, tactex.backend) == ("oracle", "oracle/tactex")
    assert [o.kind for o in result.objects] == [o.kind for o in tactex.objects]
    figures = summary(result)
    # dropping the edge band moves the median up the fruit: keeping the band's pixels (inner depth) does not
    assert figures["centroid_error_mm"] < 1.0 < summary(tactex)["centroid_error_mm"]
    assert figures["objects"] == len(result.objects) >= 2 and figures["miou"] == 1.0 and figures["found"] == 1.0
    assert figures["false_positives_per_scene"] == 0.0
    # the visible-surface centroid lies towards the oblique camera; the answer's place near the origin
    assert figures["place_xy_offset_mm"] < 8.0 < figures["centre_xy_offset_mm"]
    assert set(figures["per_kind"]) == {o.kind for o in result.objects}

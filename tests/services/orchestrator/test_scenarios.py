"""Sc1–Sc4 cases and their grading: a perfect answer passes, a wrong one fails for the right reason."""

from __future__ import annotations

import asyncio

import pytest

from schemas.analysis import AnalysisAnswer, AnswerRequest, ObjectReport
from schemas.base import Vector3
from services.llm.answerer import Answerer
from services.llm.parser import Parser
from services.llm.settings import LlmSettings
from services.orchestrator.scenarios import SCENARIOS, Grade, ScenarioCase, build, grade, reading_errors


def perfect_answer(case: ScenarioCase, shift_m: float = 0.0, offset: float = 0.0) -> AnalysisAnswer:
    """What the pipeline answers when every stage is exact (optionally with located/measured errors)."""
    plan = Parser().parse(case.question)
    reports = [ObjectReport(kind=o.kind, position_base=Vector3(x=o.x + shift_m, y=o.y, z=0.03),
                            shore00=o.shore00 + offset, uncertainty=1.0)
               for o in case.scene.objects if o.name in case.targets]
    request = AnswerRequest(question=case.question, plan=plan, objects=reports)
    return asyncio.run(Answerer(LlmSettings(backend="rules")).answer(request))


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_cases_follow_table_1_and_a_perfect_answer_passes(scenario: str) -> None:
    for seed in range(3):
        case = build(scenario, seed)
        assert len(case.targets) == {"Sc1": 1, "Sc2": 2, "Sc3": 3, "Sc4": 5}[scenario]
        assert not case.scene.contact_mic  # TactEx's rig: camera, arm and GelSight
        got = grade(case, perfect_answer(case))
        assert got.success and got.ol_sr == 1.0, (case.question, got.failures)


def test_mislocated_mismeasured_and_failed_jobs_fail() -> None:
    case = build("Sc3", 0)
    far = grade(case, perfect_answer(case, shift_m=0.05))
    assert far.succeeded == 0 and all("not found where it is" in f for f in far.failures)
    wrong = grade(case, perfect_answer(case, offset=30.0))
    assert wrong.succeeded == 0 and "measured" in wrong.failures[0]
    failed = grade(case, None, "segmentation timed out")
    assert not failed.success and failed.ol_sr == 0.0 and "segmentation timed out" in failed.failures[0]


def test_sc2_needs_the_right_one_singled_out() -> None:
    case = build("Sc2", 0)
    answer = perfect_answer(case)
    assert grade(case, answer).extreme_right
    a, b = answer.objects[:2]  # swap the two measurements: the answer now names the wrong one
    swapped = [a.model_copy(update={"shore00": b.shore00}), b.model_copy(update={"shore00": a.shore00})]
    again = asyncio.run(Answerer(LlmSettings(backend="rules")).answer(
        AnswerRequest(question=case.question, plan=answer.plan, objects=swapped)))
    assert grade(case, again).extreme_right is False


def test_reading_errors_pool_the_found_targets_per_band_of_true_hardness() -> None:
    cases = [build(scenario, seed) for scenario in SCENARIOS for seed in range(2)]
    high = [grade(case, perfect_answer(case, offset=3.0)) for case in cases]
    assert all(len(g.readings) == g.objects for g in high)
    bands = reading_errors(high)
    assert sum(b["n"] for b in bands) == sum(g.objects for g in high)
    assert all(b["mean_error"] == 3.0 and b["rmse"] == 3.0 for b in bands)
    lost = grade(cases[0], perfect_answer(cases[0], shift_m=0.05))  # found nowhere near: no reading
    assert lost.readings == [] and reading_errors([lost]) == []
    edges = Grade("Sc1", 0, 3, 0, None, readings=[(100.0, 90.0), (85.0, 87.0), (84.9, 84.9)])
    assert reading_errors([edges]) == [
        {"band": "75-85", "n": 1, "mean_error": 0.0, "rmse": 0.0},
        {"band": "85-100", "n": 2, "mean_error": -4.0, "rmse": 7.21}]

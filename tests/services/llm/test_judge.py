"""The judge scores from the facts: good answers high, each kind of mistake marked down where it belongs."""

from __future__ import annotations

import asyncio
from collections.abc import Iterator

import pytest

from services.llm.answerer import Answerer, chat_client
from services.llm.evaluation import cases, facts_for
from services.llm.facts import facts_of
from services.llm.judge import ChatJudge, RuleJudge
from services.llm.settings import LlmSettings
from tests.services.llm.chat_server import ChatServer, Reply
from tests.services.llm.facts_helpers import missing, request, seen

JUDGE = RuleJudge()
REQUEST = request("which banana is ripest?", seen("banana", 0, -600, 68), seen("banana", -200, -350, 84),
                  seen("lime", -100, -450, 90), missing("avocado"))
GOOD = ("I found two bananas and a lime. The ripest banana is the one at the front left. "
        "The bananas measure 68 Shore 00 at the front left (ripe) and 84 Shore 00 at the back right (unripe). "
        "The lime in the centre measures 90 Shore 00, firmer than ideal. I could not find the avocado.")


def score(text: str):  # noqa: ANN201
    return JUDGE.score(REQUEST.question, REQUEST.plan, facts_of(REQUEST.objects), text)


def test_a_correct_answer_scores_full_marks() -> None:
    scores = score(GOOD)
    assert (scores.accuracy, scores.completeness, scores.clarity) == (5.0, 5.0, 5.0), scores.notes


@pytest.mark.parametrize(("text", "criterion", "note"), [
    (GOOD.replace("front left (ripe)", "back left (ripe)"), "accuracy", "banana 68 not stated at its region"),
    (GOOD.replace("ripest banana is the one at the front left", "ripest banana is the one at the back right"),
     "accuracy", "the most ripeness banana is not named"),
    (GOOD.replace("(unripe)", "(ripe)"), "accuracy", "banana 84 is firmer than ideal"),
    (GOOD.replace("90 Shore 00", "95 Shore 00"), "accuracy", "numbers that are no facts"),
    (GOOD.replace("Shore 00", "HA"), "accuracy", "unit HA"),
    (GOOD + " The mango is soft.", "accuracy", "invented objects ['mango']"),
    (GOOD.replace(" I could not find the avocado.", ""), "completeness", "avocado not reported as not found"),
    (GOOD.replace(", firmer than ideal", ""), "completeness", "ripeness of lime 90 not interpreted"),
    (GOOD.replace(" The lime in the centre measures 90 Shore 00, firmer than ideal.", ""), "completeness",
     "value of lime 90 missing"),
    (GOOD.replace(". The", ".\n\nThe"), "clarity", "more than one paragraph"),
    ("<think>x is 0 so front</think> " + GOOD, "clarity", "shows notes or reasoning"),
    (GOOD + " " + " ".join(["Bananas are a good source of potassium and fibre."] * 12), "clarity", "too long"),
    ("The bananas measure 68 Shore 00 at the front left and 84 Shore 00 at the back right. " + GOOD, "clarity",
     "does not open with an overview"),
])
def test_each_mistake_costs_points_on_its_criterion(text: str, criterion: str, note: str) -> None:
    scores = score(text)
    assert getattr(scores, criterion) < 5.0
    assert any(note in n and n.startswith(criterion) for n in scores.notes), scores.notes


def test_regions_stated_before_or_after_the_value_both_count_but_not_both_at_once() -> None:
    before = ("I found two bananas and a lime. The ripest banana is the one at the front left. At the front left, a "
              "banana measures 68 Shore 00 (ripe); at the back right, one measures 84 Shore 00 (unripe). The lime "
              "in the centre measures 90 Shore 00, firmer than ideal. I could not find the avocado.")
    assert score(before).accuracy == 5.0
    swapped = GOOD.replace("front left (ripe)", "@").replace("back right (unripe)", "front left (unripe)") \
        .replace("@", "back right (ripe)")
    assert score(swapped).accuracy <= 4.0


def test_the_embedded_writer_scores_full_marks_on_generated_scenes() -> None:
    answerer = Answerer(LlmSettings())
    for case in cases(24, seed=11):
        req = request(case.question)
        req = req.model_copy(update={"objects": facts_for(case.scene, req.plan)})
        answer = asyncio.run(answerer.answer(req))
        scores = JUDGE.score(req.question, req.plan, facts_of(req.objects), answer.text)
        assert scores.notes == [], (case.question, answer.text, scores.notes)


@pytest.fixture
def server() -> Iterator[ChatServer]:
    s = ChatServer()
    yield s
    s.close()


async def test_an_llm_judge_over_http_and_its_fallback(server: ChatServer) -> None:
    settings = LlmSettings(judge_endpoint=server.endpoint, judge_model="judge-test")
    judge = ChatJudge(chat_client(settings, settings.judge_endpoint, settings.judge_model), JUDGE)
    server.replies.extend([Reply('Scores: {"accuracy": 4, "completeness": 5, "clarity": 4.5}'), Reply("no idea")])
    facts = facts_of(REQUEST.objects)
    scores = await judge.score(REQUEST.question, REQUEST.plan, facts, GOOD)
    assert (scores.accuracy, scores.completeness, scores.clarity) == (4.0, 5.0, 4.5)
    assert "Accuracy: Are all objects" in server.requests[0]["messages"][0]["content"]
    assert '"hardness": 0' in server.requests[0]["messages"][1]["content"]
    fallback = await judge.score(REQUEST.question, REQUEST.plan, facts, GOOD)
    assert fallback.accuracy == 5.0 and "rule judge used" in fallback.notes[-1]


def test_the_benchmark_cases_follow_the_scenarios_and_the_judge_separates_swapped_regions() -> None:
    from benchmarks.llm_judge import run

    generated = cases(16, seed=5)
    assert [c.scenario for c in generated[:4]] == ["Sc1", "Sc2", "Sc3", "Sc4"]
    for case in generated:
        assert 1 <= len(case.scene.objects) <= 6
        if case.scenario == "Sc2":
            kind = case.expected.objects[0].kind
            assert sum(o.kind == kind for o in case.scene.objects) >= 2
        if case.scenario == "Sc3":
            assert len(case.expected.objects) == 3
    rows, meta = asyncio.run(run(16, 5, LlmSettings()))
    assert all(r["parse_ok"] for r in rows) and meta["backend"] == "rules"
    assert all(r["scores"]["accuracy"] == 5.0 for r in rows)
    assert sum(r["control_accuracy"] for r in rows) / len(rows) < 4.5

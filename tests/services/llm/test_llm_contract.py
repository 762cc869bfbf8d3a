"""The llm service over a real Zenoh session: plans, answers, typed errors, and the OpenAI backend."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from schemas.analysis import AnalysisRequest, AnswerRequest, PlannedObject
from schemas.health import HealthQuery
from schemas.topics import HEALTH, LLM_ANSWER, LLM_PARSE
from services.core import BadRequest, Node, NotFound
from tests.conftest import Bus, wait_alive
from tests.services.llm.chat_server import ChatServer, Reply
from tests.services.llm.facts_helpers import missing, request, seen

pytestmark = pytest.mark.slow


@pytest.fixture
async def llm(bus: Bus, node: Node) -> str:
    bus.spawn("-m", "services.llm")
    return await wait_alive(node, "llm")


async def test_plans_answers_and_typed_errors(llm: str, node: Node) -> None:
    plan = await node.call(LLM_PARSE, AnalysisRequest(text="which of the two kiwis is softer?"))
    assert (plan.intent, plan.property, plan.superlative, plan.comparative) == ("superlative", "softness", "most",
                                                                                True)
    assert plan.objects == [PlannedObject(kind="kiwi", count=2)]
    everything = await node.call(LLM_PARSE, AnalysisRequest(text="how ripe is everything on the table?"))
    assert everything.intent == "all" and everything.objects == []

    with pytest.raises(NotFound) as unknown:
        await node.call(LLM_PARSE, AnalysisRequest(text="how ripe is the durian?"))
    assert unknown.value.details["unknown"] == ["durian"] and "orange" in unknown.value.details["known"]
    assert unknown.value.service == "llm" and "I don't know 'durian'" in unknown.value.message
    with pytest.raises(BadRequest) as chat:
        await node.call(LLM_PARSE, AnalysisRequest(text="hello"))
    assert chat.value.details["reason"] == "not_a_request" and "which banana is ripest?" in chat.value.message

    facts = request("which banana is ripest?", seen("banana", 0, -600, 68), seen("banana", -200, -350, 84),
                    missing("lime"))
    answer = await node.call(LLM_ANSWER, facts)
    assert answer.backend == "rules" and answer.fallback_reason is None
    assert answer.text.startswith("I found two bananas. The ripest banana is the one at the front left.")
    assert answer.text.endswith("I could not find the lime in the scene.")
    assert [(o.region, o.ripeness) for o in answer.objects] == [("front left", "ripe"),
                                                               ("back right", "firmer than ideal, unripe"),
                                                               (None, None)]
    health = await node.call(HEALTH, HealthQuery(), service="llm", instance=llm)
    assert health.state == "ok" and health.details["backend"] == "rules"


async def test_the_answer_contract_fits_the_orchestrator(llm: str, node: Node) -> None:
    """The orchestrator sends the parsed plan back with detections' labels as kinds and metre positions."""
    plan = await node.call(LLM_PARSE, AnalysisRequest(text="how hard are the lime, the apple and the banana?"))
    reports = [seen("lime", -100, -450, 70.2), seen("apple", 50, -300, 88.0), missing("banana")]
    answer = await node.call(LLM_ANSWER, AnswerRequest(question="how hard are the lime, the apple and the banana?",
                                                       plan=plan, objects=reports))
    assert answer.plan == plan and len(answer.objects) == 3
    assert "The lime in the centre measures 70 Shore 00, which is ripe." in answer.text


@pytest.fixture
def chat() -> Iterator[ChatServer]:
    s = ChatServer()
    yield s
    s.close()


async def test_the_service_uses_an_openai_endpoint_and_falls_back(bus: Bus, node: Node, chat: ChatServer) -> None:
    good = ("I found a lime. The lime in the centre has a hardness of 70 Shore 00, which is ripe.")
    chat.replies.extend([Reply(good), Reply("The lime at the back right is 95 HA.")])
    bus.spawn("-m", "services.llm", env={"TACTEX_LLM_BACKEND": "openai", "TACTEX_LLM_ENDPOINT": chat.endpoint,
                                         "TACTEX_LLM_MODEL": "tiny", "TACTEX_LLM_TIMEOUT_S": "5"})
    await wait_alive(node, "llm")
    facts = request("how ripe is the lime?", seen("lime", -100, -450, 70.2))
    first = await node.call(LLM_ANSWER, facts)
    assert (first.backend, first.text, first.fallback_reason) == ("openai:tiny", good, None)
    second = await node.call(LLM_ANSWER, facts)
    assert second.backend == "rules" and "HA" in (second.fallback_reason or "")
    assert second.text == "I found a lime. The lime in the centre measures 70 Shore 00, which is ripe."
    assert chat.requests[0]["model"] == "tiny"

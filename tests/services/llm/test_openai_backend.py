"""The OpenAI-compatible backend over a real local HTTP exchange, the fact check, and the fallback."""

from __future__ import annotations

import json
from collections.abc import Iterator

import pytest

from services.llm.answerer import Answerer
from services.llm.checker import problems
from services.llm.facts import facts_of
from services.llm.openai_backend import BackendError, ChatClient, completions_url, strip_reasoning
from services.llm.settings import LlmSettings
from services.llm.vocabulary import Vocabulary
from tests.conftest import free_port
from tests.services.llm.chat_server import ChatServer, Reply
from tests.services.llm.facts_helpers import missing, request, seen

BANANAS = request("which banana is ripest?", seen("banana", 0, -600, 68.4), seen("banana", -200, -350, 84.0),
                  missing("lime"))
GOOD = ("I found two bananas. The ripest banana is the one at the front left, at 68 Shore 00, which is ripe. "
        "The banana at the back right measures 84 Shore 00 and is firmer than ideal, so it is unripe. "
        "I could not find the lime.")


@pytest.fixture
def server() -> Iterator[ChatServer]:
    s = ChatServer()
    yield s
    s.close()


def settings(endpoint: str, **kw: object) -> LlmSettings:
    return LlmSettings(backend="openai", endpoint=endpoint, model="tiny-test", api_key="sk-test", **kw)  # type: ignore[arg-type]


def test_urls_and_reasoning_removal() -> None:
    assert completions_url("http://h:1/v1/") == "http://h:1/v1/chat/completions"
    assert completions_url("http://h:1") == "http://h:1/v1/chat/completions"
    assert strip_reasoning("<think>x < -170 so back</think>\n\nThe lime is ripe.") == "The lime is ripe."
    assert strip_reasoning("thinking without an opening tag</think>The lime\nis ripe.") == "The lime is ripe."


async def test_the_request_carries_the_seed_prompt_and_the_facts(server: ChatServer) -> None:
    server.replies.append(Reply("<think>the first banana is at x=0</think>" + GOOD))
    answer = await Answerer(settings(server.endpoint)).answer(BANANAS)
    assert answer.backend == "openai:tiny-test" and answer.fallback_reason is None
    assert answer.text == GOOD
    body = server.requests[0]
    assert server.paths == ["/v1/chat/completions"]
    assert server.headers[0]["Authorization"] == "Bearer sk-test"
    assert body["model"] == "tiny-test" and body["temperature"] == 0.1
    system, user = body["messages"][0]["content"], body["messages"][1]["content"]
    assert "Here are 10 rules to follow" in system and "x < -170 -> back" in system and '"HA"' in system
    assert "banana 60-75 Shore 00" in system and "lime 65-80 Shore 00" in system
    items = json.loads(user.split("Items: ", 1)[1])
    assert items == [{"object": "banana", "x": 0, "y": -600, "hardness": 68.4},
                     {"object": "banana", "x": -200, "y": -350, "hardness": 84.0},
                     {"object": "lime", "x": 0, "y": 0, "hardness": 0}]
    assert "which banana is ripest?" in user and "explicitly" in user
    assert [o.region for o in answer.objects] == ["front left", "back right", None]


@pytest.mark.parametrize(("text", "problem"), [
    (GOOD.replace("68 Shore 00", "68 HA"), '"HA"'),
    (GOOD.replace("front left", "back left"), "does not put the banana of 68 Shore 00"),
    (GOOD.replace("I could not find the lime.", ""), "does not say that the lime was not found"),
    (GOOD + " The mango is soft.", "names objects that are not in the facts: mango"),
    (GOOD.replace("84 Shore 00", "91 Shore 00"), "states numbers that are not facts: 91"),
    (GOOD.replace("at 68 Shore 00", "at x = -150 mm"), "states numbers that are not facts: 150"),
    ("<think>hmm</think>" + GOOD, "reasoning"),
    (GOOD.replace(". The banana at", ".\n\nThe banana at"), "more than one paragraph"),
])
async def test_an_answer_that_is_not_true_to_the_facts_is_replaced(server: ChatServer, text: str,
                                                                    problem: str) -> None:
    facts = facts_of(BANANAS.objects)
    assert any(problem in p for p in problems(text, facts, Vocabulary.default())), problems(text, facts,
                                                                                         Vocabulary.default())
    server.replies.append(Reply(raw=json.dumps({"choices": [{"message": {"content": text}}]})))
    answer = await Answerer(settings(server.endpoint)).answer(BANANAS)
    if "<think>" in text:  # the backend strips reasoning itself, so that answer stands
        assert answer.backend == "openai:tiny-test"
        return
    assert answer.backend == "rules" and "rejected" in (answer.fallback_reason or "")
    assert answer.text.startswith("I found two bananas. The ripest banana is the one at the front left.")


async def test_server_errors_bad_bodies_timeouts_and_no_server_fall_back(server: ChatServer) -> None:
    server.replies.extend([Reply(status=500), Reply(raw="not json"), Reply(GOOD, delay_s=1.5)])
    answerer = Answerer(settings(server.endpoint, timeout_s=0.5))
    reasons = [(await answerer.answer(BANANAS)).fallback_reason or "" for _ in range(3)]
    assert "answered 500" in reasons[0]
    assert "no chat completion" in reasons[1]
    assert "ReadTimeout" in reasons[2]
    nobody = Answerer(settings(f"http://127.0.0.1:{free_port()}/v1", timeout_s=0.5))
    answer = await nobody.answer(BANANAS)
    assert answer.backend == "rules" and "ConnectError" in (answer.fallback_reason or "")


async def test_the_client_raises_a_typed_error() -> None:
    client = ChatClient(f"http://127.0.0.1:{free_port()}", "m", timeout_s=0.3)
    with pytest.raises(BackendError) as caught:
        await client.complete([{"role": "user", "content": "hi"}])
    assert caught.value.code == "unavailable"


def test_the_openai_backend_needs_an_endpoint() -> None:
    with pytest.raises(ValueError, match="TACTEX_LLM_ENDPOINT"):
        LlmSettings(backend="openai")


def test_the_embedded_answers_pass_the_fact_check() -> None:
    facts = facts_of(BANANAS.objects)
    text = Answerer(LlmSettings()).embedded.write(BANANAS.question, BANANAS.plan, facts)
    assert problems(text, facts, Vocabulary.default()) == []

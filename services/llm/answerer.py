"""Facts → `AnalysisAnswer`: the configured backend writes, the checker vets, the embedded writer backs up.

Backends are registered by name. "rules" is the embedded writer alone; "openai" asks an
OpenAI-compatible endpoint with the seed's prompt and keeps its paragraph only when the fact
checker finds nothing wrong — otherwise (or when the call fails) the embedded paragraph is returned
and `fallback_reason` says why.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence
from typing import Protocol

from schemas.analysis import AnalysisAnswer, AnalysisPlan, AnswerRequest
from services.llm import checker, prompt
from services.llm.facts import Fact, enriched, facts_of
from services.llm.openai_backend import BackendError, ChatClient
from services.llm.settings import LlmSettings
from services.llm.vocabulary import Vocabulary
from services.llm.writer import RulesWriter

log = logging.getLogger(__name__)


class Writer(Protocol):
    name: str

    async def write(self, question: str, plan: AnalysisPlan, facts: Sequence[Fact]) -> str: ...


class ChatWriter:
    """An LLM behind an OpenAI-compatible endpoint, prompted with the seed's ten rules."""

    def __init__(self, client: ChatClient) -> None:
        self.client = client
        self.name = f"openai:{client.model}"

    async def write(self, question: str, plan: AnalysisPlan, facts: Sequence[Fact]) -> str:
        return await self.client.complete(prompt.messages(question, plan, facts))


def chat_client(settings: LlmSettings, endpoint: str | None = None, model: str | None = None) -> ChatClient:
    key = settings.api_key.get_secret_value() if settings.api_key else None
    return ChatClient(endpoint or settings.endpoint or "", model or settings.model, api_key=key,
                      timeout_s=settings.timeout_s, temperature=settings.temperature, max_tokens=settings.max_tokens)


BACKENDS: dict[str, Callable[[LlmSettings], Writer | None]] = {
    "rules": lambda settings: None,  # the embedded writer needs no second opinion
    "openai": lambda settings: ChatWriter(chat_client(settings)),
}


class Answerer:
    def __init__(self, settings: LlmSettings, vocabulary: Vocabulary | None = None) -> None:
        self.vocabulary = vocabulary or Vocabulary.default()
        self.embedded = RulesWriter(self.vocabulary)
        self.primary = BACKENDS[settings.backend](settings)

    @property
    def backend(self) -> str:
        return self.primary.name if self.primary else self.embedded.name

    async def answer(self, request: AnswerRequest) -> AnalysisAnswer:
        facts = facts_of(request.objects)
        text, backend, reason = None, self.embedded.name, None
        if self.primary is not None:
            try:
                candidate = await self.primary.write(request.question, request.plan, facts)
            except BackendError as exc:
                reason = f"{self.primary.name} failed: {exc.message}"
            else:
                issues = checker.problems(candidate, facts, self.vocabulary)
                if issues:
                    reason = f"{self.primary.name} answer rejected: {'; '.join(issues)}"
                else:
                    text, backend = candidate, self.primary.name
            if reason:
                log.warning("falling back to the embedded writer: %s", reason)
        if text is None:
            text = self.embedded.write(request.question, request.plan, facts)
        return AnalysisAnswer(text=text, plan=request.plan, objects=enriched(facts), backend=backend,
                              fallback_reason=reason)

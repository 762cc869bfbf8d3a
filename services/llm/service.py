"""The llm service: `llm.parse` (text → plan) and `llm.answer` (facts → one paragraph).

Typed errors: an unknown object is `NotFound` and a text that asks nothing is `BadRequest` carrying
the help text; both carry a `ParseRejection` as details.
"""

from __future__ import annotations

import asyncio

from schemas.analysis import AnalysisPlan, AnalysisRequest
from schemas.topics import LLM_ANSWER, LLM_PARSE
from services.core import Node
from services.llm.answerer import Answerer
from services.llm.parser import Parser
from services.llm.settings import LlmSettings


async def main(node: Node, settings: LlmSettings | None = None) -> None:
    settings = settings or LlmSettings()
    parser = Parser()
    answerer = Answerer(settings, parser.vocabulary)

    def parse(request: AnalysisRequest) -> AnalysisPlan:
        return parser.parse(request.text)

    node.serve(LLM_PARSE, parse)
    node.serve(LLM_ANSWER, answerer.answer)
    node.set_health_check(lambda: ("ok", {"backend": answerer.backend, "endpoint": settings.endpoint}))
    await asyncio.Event().wait()  # serve until the runtime cancels us

"""An OpenAI-compatible chat endpoint (`POST {endpoint}/chat/completions`) over httpx.

Works with any server that speaks the OpenAI chat API (vLLM, llama.cpp server, Ollama, Groq, …).
Reasoning models wrap their thinking in <think> tags (seed rule 10); it is removed here.
"""

from __future__ import annotations

import re
from typing import Any

import httpx

from services.core.errors import ServiceUnavailable

_THINK = re.compile(r"<think>.*?</think>", re.DOTALL | re.IGNORECASE)


class BackendError(ServiceUnavailable):
    """The endpoint could not be reached or answered something that is not a chat completion."""


def strip_reasoning(text: str) -> str:
    text = _THINK.sub("", text)
    if "</think>" in text.lower():  # an opening tag the server left out
        text = text[text.lower().rindex("</think>") + len("</think>"):]
    paragraphs = [" ".join(p.split()) for p in re.split(r"\n\s*\n", text.strip())]
    return "\n\n".join(p for p in paragraphs if p)


def completions_url(endpoint: str) -> str:
    base = endpoint.rstrip("/")
    return f"{base}/chat/completions" if base.endswith("/v1") else f"{base}/v1/chat/completions"


class ChatClient:
    def __init__(self, endpoint: str, model: str, *, api_key: str | None = None, timeout_s: float = 20.0,
                 temperature: float = 0.1, max_tokens: int = 2048) -> None:
        self.url = completions_url(endpoint)
        self.model = model
        self.headers = {"Authorization": f"Bearer {api_key}"} if api_key else {}
        self.timeout_s, self.temperature, self.max_tokens = timeout_s, temperature, max_tokens

    async def complete(self, messages: list[dict[str, str]]) -> str:
        body: dict[str, Any] = {"model": self.model, "messages": messages, "temperature": self.temperature,
                                "max_tokens": self.max_tokens, "stream": False}
        try:
            async with httpx.AsyncClient(timeout=self.timeout_s) as client:
                response = await client.post(self.url, json=body, headers=self.headers)
                response.raise_for_status()
                content = response.json()["choices"][0]["message"]["content"]
        except httpx.HTTPStatusError as exc:
            raise BackendError(f"{self.url} answered {exc.response.status_code}") from exc
        except httpx.HTTPError as exc:
            raise BackendError(f"{self.url}: {type(exc).__name__} {exc}".strip()) from exc
        except (ValueError, KeyError, IndexError, TypeError) as exc:
            raise BackendError(f"{self.url} answered no chat completion ({type(exc).__name__})") from exc
        if not isinstance(content, str):
            raise BackendError(f"{self.url} answered no text")
        return strip_reasoning(content)

"""LLM service settings. Env prefix `TACTEX_LLM_`."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, SecretStr, model_validator
from pydantic_settings import BaseSettings, SettingsConfigDict


class LlmSettings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="TACTEX_LLM_", extra="ignore")

    backend: Literal["rules", "openai"] = Field(
        "rules", description="rules: the embedded writer; openai: an OpenAI-compatible endpoint, checked "
                             "against the facts, with the embedded writer as fallback")
    endpoint: str | None = Field(None, description="base URL of the API, e.g. http://127.0.0.1:8080/v1")
    model: str = "deepseek-r1-distill-llama-70b"
    api_key: SecretStr | None = None
    timeout_s: float = Field(20.0, gt=0, description="per call; under llm.answer's 30 s so the fallback fits")
    temperature: float = Field(0.1, ge=0, le=2)
    max_tokens: int = Field(2048, ge=16, description="room for a reasoning model's <think> part")
    judge_endpoint: str | None = Field(None, description="LLM-as-a-judge endpoint (benchmark); none: rule judge")
    judge_model: str = "llama-4-maverick-17b-128e-instruct"

    @model_validator(mode="after")
    def _endpoint_for_openai(self) -> LlmSettings:
        if self.backend == "openai" and not self.endpoint:
            raise ValueError("backend 'openai' needs TACTEX_LLM_ENDPOINT")
        return self

"""Language: requests → analysis plans (`parser`), facts → one answer paragraph (`answerer`), and a judge.

Deterministic and offline by default (backend "rules"); an OpenAI-compatible endpoint can write the
answer instead, checked against the facts before it is used (`TACTEX_LLM_BACKEND=openai`).
"""

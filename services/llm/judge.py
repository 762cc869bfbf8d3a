"""Scoring an answer from the facts, 0–5 on the seed's three criteria (appendix C.2).

Accuracy: are the objects, values, regions, ripeness verdicts and the superlative right, with nothing
invented? Completeness: is every object mentioned with its value, ripeness interpreted for banana,
lime and lemon, each missing object reported, and a superlative question answered? Clarity: one
concise paragraph of short sentences that opens with an overview and shows no reasoning.

`RuleJudge` reads the answer back deterministically (services/llm/reading.py); `ChatJudge` asks an
LLM with the seed's evaluator prompt and falls back to the rule judge when the call fails.
"""

from __future__ import annotations

import json
import re
from collections.abc import Sequence
from dataclasses import dataclass, field

from schemas.analysis import AnalysisPlan
from services.llm import degrees
from services.llm.checker import NEGATION, allowed_numbers, word_budget
from services.llm.facts import Fact
from services.llm.openai_backend import BackendError, ChatClient
from services.llm.prompt import facts_json
from services.llm.reading import (
    VALUE_TOLERANCE,
    kinds_named,
    phrase_matches,
    placed,
    region_phrases,
    sentences,
    tokens,
    values,
)
from services.llm.ripeness import SEED_IDEAL_RANGES
from services.llm.vocabulary import Vocabulary

VERDICT_WORDS: dict[str, frozenset[str]] = {
    "ripe": frozenset({"ripe"}),
    "firmer than ideal": frozenset({"unripe", "underripe", "firmer"}),
    "softer than ideal": frozenset({"overripe", "softer"}),
}
_ALL_VERDICT_WORDS = frozenset().union(*VERDICT_WORDS.values())
_DEGREE_WORDS = frozenset(w for pair in degrees.WORDS.values() for phrase in pair for w in phrase.split()
                          if w not in ("less", "hard", "soft", "ripe")) | {"most", "least", "equally"}


@dataclass
class Scores:
    accuracy: float
    completeness: float
    clarity: float
    notes: list[str] = field(default_factory=list)


@dataclass
class _Tally:
    passed: int = 0
    total: int = 0
    notes: list[str] = field(default_factory=list)

    def check(self, ok: bool, note: str) -> None:
        self.total += 1
        self.passed += ok
        if not ok:
            self.notes.append(note)

    def score(self) -> float:
        return round(5.0 * self.passed / self.total, 2) if self.total else 5.0


def verdict_windows(text: str, fact: Fact, vocabulary: Vocabulary) -> list[set[str]]:
    """The words beside each statement of `fact`'s value (up to the neighbouring values), in sentences
    that name its kind and with its region beside the value: another kind's equal value is not it."""
    assert fact.region is not None
    windows = []
    for part in sentences(text):
        if fact.kind not in kinds_named(part, vocabulary):
            continue
        toks = tokens(part)
        positions = [i for i, t in enumerate(toks) if t.value is not None]
        for n, pos in enumerate(positions):
            value = toks[pos].value
            if value is None or abs(value - fact.shore00) > VALUE_TOLERANCE:
                continue
            window = toks[positions[n - 1] + 1 if n else 0:positions[n + 1] if n + 1 < len(positions) else len(toks)]
            if any(phrase_matches(p.words, fact.region) for p in region_phrases(window)):
                windows.append({t.text for t in window})
    return windows


def expected_extremes(plan: AnalysisPlan, found: Sequence[Fact]) -> list[list[Fact]]:
    """For a superlative: per compared group, the facts that may be named (ties within CLOSE_SHORE00)."""
    end = plan.superlative or "most"
    planned = {o.kind for o in plan.objects}
    if plan.property == "ripeness" or len(planned) == 1:
        groups: dict[str, list[Fact]] = {}
        for fact in found:
            if not planned or fact.kind in planned:
                groups.setdefault(fact.kind, []).append(fact)
        compared = [g for g in groups.values() if len(g) > 1]
    else:
        compared = [list(found)] if len(found) > 1 else []
    extremes = []
    for group in compared:
        best = max(degrees.score(plan.property, end, f.shore00) for f in group)
        extremes.append([f for f in group if best - degrees.score(plan.property, end, f.shore00)
                         < degrees.CLOSE_SHORE00])
    return extremes


def names_extreme(text: str, candidates: list[Fact]) -> bool:
    """A sentence with a degree word ("ripest", "softer") that places one of the candidates."""
    for part in sentences(text):
        toks = tokens(part)
        if not {t.text for t in toks} & _DEGREE_WORDS:
            continue
        phrases = [p.words for p in region_phrases(toks)]
        stated = [t.value for t in toks if t.value is not None]
        for fact in candidates:
            assert fact.region is not None
            if any(phrase_matches(words, fact.region) for words in phrases) or any(
                    abs(v - fact.shore00) <= VALUE_TOLERANCE for v in stated):
                return True
    return False


class RuleJudge:
    name = "rules"

    def __init__(self, vocabulary: Vocabulary | None = None) -> None:
        self.vocabulary = vocabulary or Vocabulary.default()

    def score(self, question: str, plan: AnalysisPlan, facts: Sequence[Fact], text: str) -> Scores:
        accuracy, completeness = self._accuracy(plan, facts, text), self._completeness(plan, facts, text)
        clarity, clarity_notes = self._clarity(facts, text)
        return Scores(accuracy.score(), completeness.score(), clarity,
                      accuracy.notes + completeness.notes + clarity_notes)

    def _accuracy(self, plan: AnalysisPlan, facts: Sequence[Fact], text: str) -> _Tally:
        tally = _Tally()
        found = [f for f in facts if f.found]
        hits = placed(text, facts)
        for fact in found:
            tally.check(fact.index in hits, f"accuracy: {fact.kind} {fact.shore00:g} not stated at its region")
            if fact.ripeness and fact.ripeness.verdict:
                said = [w & _ALL_VERDICT_WORDS for w in verdict_windows(text, fact, self.vocabulary)]
                wrong = [s for s in said if s and not s & VERDICT_WORDS[fact.ripeness.verdict]]
                tally.check(not wrong, f"accuracy: {fact.kind} {fact.shore00:g} is {fact.ripeness.verdict}")
        invented = kinds_named(text, self.vocabulary) - {f.kind for f in facts}
        tally.check(not invented, f"accuracy: invented objects {sorted(invented)}")
        allowed = allowed_numbers(facts)
        stray = [v for v in values(text) if not (v.is_integer() and v <= 10)
                 and not any(abs(v - a) <= VALUE_TOLERANCE for a in allowed)]
        tally.check(not stray, f"accuracy: numbers that are no facts {stray}")
        tally.check(not re.search(r"\bHA\b", text), "accuracy: unit HA")
        if plan.intent == "superlative":
            for candidates in expected_extremes(plan, found):
                tally.check(names_extreme(text, candidates),
                            f"accuracy: the {plan.superlative} {plan.property} {candidates[0].kind} is not named")
        return tally

    def _completeness(self, plan: AnalysisPlan, facts: Sequence[Fact], text: str) -> _Tally:
        tally = _Tally()
        found = [f for f in facts if f.found]
        named = kinds_named(text, self.vocabulary)
        stated = values(text)
        for kind in dict.fromkeys(f.kind for f in found):
            tally.check(kind in named, f"completeness: {kind} not mentioned")
        for fact in found:
            tally.check(any(abs(v - fact.shore00) <= VALUE_TOLERANCE for v in stated),
                        f"completeness: value of {fact.kind} {fact.shore00:g} missing")
            if fact.kind in SEED_IDEAL_RANGES:
                tally.check(any(w & _ALL_VERDICT_WORDS for w in verdict_windows(text, fact, self.vocabulary)),
                            f"completeness: ripeness of {fact.kind} {fact.shore00:g} not interpreted")
        for kind in dict.fromkeys(f.kind for f in facts if not f.found and f.kind not in {g.kind for g in found}):
            tally.check(any(kind in kinds_named(s, self.vocabulary) and NEGATION.search(s) for s in sentences(text)),
                        f"completeness: {kind} not reported as not found")
        if plan.intent == "superlative" and expected_extremes(plan, found):
            tally.check(any(t.text in _DEGREE_WORDS for t in tokens(text)), "completeness: superlative not answered")
        return tally

    @staticmethod
    def _clarity(facts: Sequence[Fact], text: str) -> tuple[float, list[str]]:
        score, notes = 5.0, []

        def penalty(amount: float, note: str) -> None:
            nonlocal score
            score -= amount
            notes.append(f"clarity: {note}")

        parts = sentences(text)
        lengths = [len(s.split()) for s in parts] or [0]
        if not text.strip():
            return 0.0, ["clarity: empty"]
        if re.search(r"\n\s*\n", text.strip()):
            penalty(1, "more than one paragraph")
        if len(text.split()) > word_budget(len(facts)):
            penalty(1, "too long")
        if sum(lengths) / len(lengths) > 25:
            penalty(1, "long sentences")
        if max(lengths) > 40:
            penalty(0.5, "a sentence over 40 words")
        if values(parts[0]) and len(facts) > 1:
            penalty(1, "does not open with an overview")
        if re.search(r"<think|\bnote:|\breasoning\b", text, re.IGNORECASE):
            penalty(1, "shows notes or reasoning")
        if re.search(r"\b(\w+) \1\b", text, re.IGNORECASE):
            penalty(0.5, "a repeated word")
        return max(score, 0.0), notes


JUDGE_SYSTEM = """You are an expert evaluator of scene and hardness descriptions output by an LLM. You will \
receive:

1. A structured list of objects with positions (x, y) in millimetres and hardnesses (Shore 00)
2. A description generated by a model

Locations follow these rules: x < -170 -> back, -170 <= x <= -20 -> centre, x > -20 -> front; y < -520 -> \
left, -520 <= y <= -400 -> centre, y > -400 -> right. Ripeness is interpreted for bananas (ideal 60-75 Shore \
00), limes and lemons (65-80): above the range unripe, below overripe, within ripe. A hardness of 0 means the \
object was not found.

Your task: evaluate the description on the following criteria with a score from 0 (very bad) to 5 (very good):

- Accuracy: Are all objects, positions, and non-zero hardness values correctly described? Is their (relative) \
position correct? (0-5)
- Completeness: Are all objects mentioned? Is ripeness interpreted in the cases of lime, lemon or banana? In \
case of hardness 0, is the feedback given that the object was not present in the scene? (0-5)
- Clarity and coherence: Is the description understandable, concise, and fluent? Does the response flow \
logically and consistently from start to finish? Does it make sense? (0-5)

Reply with one JSON object only: {"accuracy": <0-5>, "completeness": <0-5>, "clarity": <0-5>}"""


class ChatJudge:
    """The seed's LLM-as-a-judge over an OpenAI-compatible endpoint; the rule judge when it fails."""

    def __init__(self, client: ChatClient, fallback: RuleJudge) -> None:
        self.client, self.fallback = client, fallback
        self.name = f"openai:{client.model}"

    async def score(self, question: str, plan: AnalysisPlan, facts: Sequence[Fact], text: str) -> Scores:
        user = f"Question: {question!r}\nObjects: {facts_json(facts)}\nDescription: {text}"
        try:
            reply = await self.client.complete([{"role": "system", "content": JUDGE_SYSTEM},
                                                {"role": "user", "content": user}])
            match = re.search(r"\{.*\}", reply, re.DOTALL)
            data = json.loads(match.group(0)) if match else {}
            numbers = [float(data[k]) for k in ("accuracy", "completeness", "clarity")]
        except (BackendError, ValueError, KeyError, TypeError) as exc:
            scores = self.fallback.score(question, plan, facts, text)
            scores.notes.append(f"llm judge failed ({exc}); rule judge used")
            return scores
        return Scores(*(min(max(n, 0.0), 5.0) for n in numbers))

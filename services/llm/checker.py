"""Is a paragraph true to the facts? The gate an LLM's answer passes before anyone reads it.

Every found object's kind, value and region must be stated; every object that was not found must be
reported as such; no other kind and no number that is not a fact (a value, an ideal-range bound of
a present kind, or a small count) may appear; the unit is Shore 00, never "HA"; one paragraph, no
reasoning. Any problem sends the answer back to the embedded writer.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

from services.llm.facts import Fact
from services.llm.reading import VALUE_TOLERANCE, kinds_named, placed, sentences, values
from services.llm.ripeness import ideal_range
from services.llm.vocabulary import Vocabulary
from services.llm.wording import shore

MAX_COUNT = 10  # integers up to this may be counts ("2 bananas"), not values
NEGATION = re.compile(r"\b(not|no|couldn't|cannot|can't|missing|absent|unable|nowhere)\b", re.IGNORECASE)
_HA = re.compile(r"\bHA\b")


def word_budget(n_objects: int) -> int:
    """Most words a concise paragraph needs for `n_objects` facts (rule 9: be very concise)."""
    return 40 + 30 * n_objects


def allowed_numbers(facts: Sequence[Fact]) -> list[float]:
    numbers = [f.shore00 for f in facts if f.found]
    for kind in {f.kind for f in facts}:
        numbers += list(ideal_range(kind) or ())
    return numbers


def problems(text: str, facts: Sequence[Fact], vocabulary: Vocabulary) -> list[str]:
    text = text.strip()
    if not text:
        return ["the answer is empty"]
    found = [f for f in facts if f.found]
    found_kinds = {f.kind for f in found}
    issues: list[str] = []
    if "<think" in text.lower() or "</think>" in text.lower():
        issues.append("reasoning left in the answer")
    if _HA.search(text):
        issues.append('the unit is Shore 00, not "HA"')
    if re.search(r"\n\s*\n", text):
        issues.append("more than one paragraph")
    if len(text.split()) > word_budget(len(facts)):
        issues.append(f"{len(text.split())} words, more than {word_budget(len(facts))}")
    named = kinds_named(text, vocabulary)
    invented = named - {f.kind for f in facts}
    if invented:
        issues.append(f"names objects that are not in the facts: {', '.join(sorted(invented))}")
    if found_kinds - named:
        issues.append(f"does not mention: {', '.join(sorted(found_kinds - named))}")
    for kind in sorted({f.kind for f in facts if not f.found} - found_kinds):
        if not any(kind in kinds_named(s, vocabulary) and NEGATION.search(s) for s in sentences(text)):
            issues.append(f"does not say that the {kind} was not found")
    allowed = allowed_numbers(facts)
    stray = [v for v in values(text) if not (v.is_integer() and v <= MAX_COUNT)
             and not any(abs(v - a) <= VALUE_TOLERANCE for a in allowed)]
    if stray:
        issues.append(f"states numbers that are not facts: {', '.join(f'{v:g}' for v in stray)}")
    hits = placed(text, facts)
    for fact in found:
        if fact.index not in hits:
            assert fact.region is not None
            issues.append(f"does not put the {fact.kind} of {shore(fact.shore00)} {fact.region.phrase}")
    return issues

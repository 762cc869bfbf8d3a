"""The embedded answer generator: one concise paragraph from the facts, by the seed's ten rules.

Order (rule 3): an overview of what was found; the superlative or comparison asked for, explicitly;
each kind's values with region and ripeness; a comparison within a kind (rules 4–5: never ripeness
across kinds); and at the end what was not found (rule 8). No coordinates (rule 1), the unit
"Shore 00", short sentences (rule 9). Deterministic.
"""

from __future__ import annotations

from collections.abc import Sequence

from schemas.analysis import AnalysisPlan
from services.llm import degrees
from services.llm.facts import Fact
from services.llm.ripeness import ideal_range
from services.llm.vocabulary import Vocabulary
from services.llm.wording import article, join, number_word, sentence, shore

PER_SENTENCE = 3  # values listed in one sentence before starting another
ORDINALS = ("first", "second", "third", "fourth", "fifth", "sixth", "next")


def qualifiers(found: Sequence[Fact]) -> dict[int, str]:
    """Tell apart objects of one kind in one region (rule 1: relative positions): "leftmost", "frontmost"."""
    labels: dict[int, str] = {}
    cells: dict[tuple[str, str], list[Fact]] = {}
    for fact in found:
        assert fact.region is not None
        cells.setdefault((fact.kind, fact.region.name), []).append(fact)
    for group in cells.values():
        if len(group) < 2:
            continue
        across = max(f.y_mm for f in group) - min(f.y_mm for f in group)
        along = max(f.x_mm for f in group) - min(f.x_mm for f in group)
        first, last, key = ("left", "right", lambda f: f.y_mm) if across >= along else \
            ("rear", "front", lambda f: f.x_mm)
        ordered = sorted(group, key=key)
        for i, fact in enumerate(ordered):  # "leftmost", "second leftmost", …, "rightmost"
            labels[fact.index] = (f"{last}most" if i == len(ordered) - 1 else f"{first}most" if i == 0
                                  else f"{ORDINALS[min(i, len(ORDINALS) - 1)]} {first}most")
    return labels


class RulesWriter:
    """Backend "rules": the deterministic writer every answer falls back to."""

    name = "rules"

    def __init__(self, vocabulary: Vocabulary | None = None) -> None:
        self.vocabulary = vocabulary or Vocabulary.default()

    def write(self, question: str, plan: AnalysisPlan, facts: Sequence[Fact]) -> str:
        found = [f for f in facts if f.found]
        labels = qualifiers(found)
        groups: dict[str, list[Fact]] = {}
        for fact in found:
            groups.setdefault(fact.kind, []).append(fact)
        parts = [self._overview(groups, facts)]
        if plan.intent == "superlative" and found:
            parts += self._superlative(plan, groups, found, labels)
        for kind, group in groups.items():
            parts += self._values(kind, group, labels)
        parts += self._shortfall(plan, groups)
        parts += self._unmeasured(facts)
        parts += self._not_found(plan, facts, [f.kind for f in facts if f.report.error], groups)
        return " ".join(sentence(p) for p in parts if p)

    # --- pieces -------------------------------------------------------------------------------------
    def _noun(self, kind: str, count: int = 1) -> str:
        return self.vocabulary.noun(kind, count)

    def _overview(self, groups: dict[str, list[Fact]], facts: Sequence[Fact]) -> str:
        if not groups:
            return "" if facts else "I found nothing on the table to measure"
        counted = [f"{article(self._noun(k))} {self._noun(k)}" if len(g) == 1
                   else f"{number_word(len(g))} {self._noun(k, len(g))}" for k, g in groups.items()]
        return f"I found {join(counted)}"

    @staticmethod
    def _where(fact: Fact, labels: dict[int, str]) -> str:
        assert fact.region is not None
        label = labels.get(fact.index)
        return f"the {label} one {fact.region.phrase}" if label else f"the one {fact.region.phrase}"

    def _superlative(self, plan: AnalysisPlan, groups: dict[str, list[Fact]], found: list[Fact],
                     labels: dict[int, str]) -> list[str]:
        end = plan.superlative or "most"
        planned = {o.kind for o in plan.objects}
        if plan.property == "ripeness" or len(planned) == 1:  # ripeness only within a kind (rule 5)
            compared = [g for k, g in groups.items() if len(g) > 1 and (not planned or k in planned)]
            if not compared:
                if len(groups) > 1 and plan.property == "ripeness":
                    return ["I only compare ripeness within one kind, so here is each one on its own"]
                only = next(iter(groups))
                return [f"I found only one {self._noun(only)}, so there is nothing to compare it with"]
            return [self._extreme(plan, end, group, labels, kind) for kind, group in
                    ((g[0].kind, g) for g in compared)]
        if len(found) < 2:
            return ["I found only one object, so there is nothing to compare it with"]
        return [self._extreme(plan, end, found, labels, None)]

    def _extreme(self, plan: AnalysisPlan, end: degrees.End, group: list[Fact], labels: dict[int, str],
                 kind: str | None) -> str:
        ranked = sorted(group, key=lambda f: degrees.score(plan.property, end, f.shore00), reverse=True)
        best, runner = ranked[0], ranked[1]
        comparative, superlative = degrees.WORDS[(plan.property, end)]
        if abs(best.shore00 - runner.shore00) < degrees.CLOSE_SHORE00:
            tied = [f for f in ranked if abs(f.shore00 - best.shore00) < degrees.CLOSE_SHORE00]
            equally = f"about equally {degrees.ADJECTIVE[plan.property]}"
            if kind is None:
                return f"the {superlative} are {join([self._designation(f, labels, None) for f in tied])}, {equally}"
            places = join([self._where(f, labels) for f in tied])
            return f"the {superlative} {self._noun(kind, 2)} are {places}, {equally}"
        if kind is None:  # across kinds (hardness or softness): name the kind
            if len(group) == 2:
                return (f"{self._designation(best, labels, None)} is {comparative} than "
                        f"{self._designation(runner, labels, None)}")
            return f"the {superlative} one is {self._designation(best, labels, None)}"
        if len(group) == 2 and plan.comparative:
            return f"of the two {self._noun(kind, 2)}, {self._where(best, labels)} is {comparative}"
        return f"the {superlative} {self._noun(kind)} is {self._where(best, labels)}"

    def _designation(self, fact: Fact, labels: dict[int, str], kind: str | None) -> str:
        """"the apple at the front left" (across kinds) or "the one at …" (within one kind)."""
        assert fact.region is not None
        if kind is not None:
            return self._where(fact, labels)
        label = labels.get(fact.index)
        return f"the {label + ' ' if label else ''}{self._noun(fact.kind)} {fact.region.phrase}"

    def _values(self, kind: str, group: list[Fact], labels: dict[int, str]) -> list[str]:
        noun = self._noun(kind)
        if len(group) == 1:
            fact = group[0]
            assert fact.region is not None
            return [f"the {noun} {fact.region.phrase} measures {shore(fact.shore00)}{self._ripeness_clause(fact)}"]
        items = []
        for fact in group:
            assert fact.region is not None
            notes = [n for n in (labels.get(fact.index), fact.ripeness.label if fact.ripeness else None) if n]
            items.append(f"{shore(fact.shore00)} {fact.region.phrase}" + (f" ({', '.join(notes)})" if notes else ""))
        chunks = [items[i:i + PER_SENTENCE] for i in range(0, len(items), PER_SENTENCE)]
        parts = [f"the {self._noun(kind, len(group))} measure {join(chunks[0])}"]
        parts += [f"the other {noun} measures {chunk[0]}" if len(chunk) == 1
                  else f"the other {self._noun(kind, len(chunk))} measure {join(chunk)}" for chunk in chunks[1:]]
        return [*parts, self._within_kind(group, labels)]

    @staticmethod
    def _ripeness_clause(fact: Fact) -> str:
        ripeness = fact.ripeness
        if ripeness is None:
            return ""
        if ripeness.verdict is None:
            return f", which suggests it is {ripeness.stage}"
        if ripeness.is_ripe:
            return ", which is ripe"
        stage = ripeness.label.removeprefix(ripeness.verdict).removeprefix(", ")
        return f", {ripeness.verdict}" + (f" ({stage})" if stage else "")

    def _within_kind(self, group: list[Fact], labels: dict[int, str]) -> str:
        """Rule 4: which one is ready to eat, or that all / none are ripe."""
        if ideal_range(group[0].kind) is None:
            return ""
        ripe = [f for f in group if f.ripeness and f.ripeness.is_ripe]
        if len(ripe) == len(group):
            return "both are ripe" if len(group) == 2 else f"all {number_word(len(group))} are ripe"
        if not ripe:
            return "probably none of them is ripe"
        if len(ripe) == 1:
            return f"{self._where(ripe[0], labels)} is the most ready to eat"
        others = [f for f in group if f not in ripe]
        if len(others) < len(ripe):  # name the shorter list
            return f"all but {join([self._where(f, labels) for f in others])} are ripe"
        return f"{join([self._where(f, labels) for f in ripe])} are ripe"

    def _shortfall(self, plan: AnalysisPlan, groups: dict[str, list[Fact]]) -> list[str]:
        parts = []
        for wanted in plan.objects:
            have = len(groups.get(wanted.kind, []))
            if wanted.count is not None and 0 < have < wanted.count:
                parts.append(f"you asked about {number_word(wanted.count)} {self._noun(wanted.kind, wanted.count)}, "
                             f"but I found only {number_word(have)}")
        return parts

    def _unmeasured(self, facts: Sequence[Fact]) -> list[str]:
        """Found but not measured (the probe or the model failed): said as such, not as "not found"."""
        return [f"I found the {self._noun(f.kind)} but could not measure it ({f.report.error})"
                for f in facts if not f.found and f.report.error]

    def _not_found(self, plan: AnalysisPlan, facts: Sequence[Fact], unmeasured: list[str],
                   groups: dict[str, list[Fact]]) -> list[str]:
        missing = [f.kind for f in facts if not f.found and f.kind not in groups and f.kind not in unmeasured]
        missing += [o.kind for o in plan.objects if o.kind not in groups and o.kind not in unmeasured]
        counts = {o.kind: o.count for o in plan.objects}
        names = [f"the {self._noun(k)}" if counts.get(k, 1) == 1 else f"any {self._noun(k, 2)}"
                 for k in dict.fromkeys(missing)]
        return [f"I could not find {join(names, 'or')} in the scene"] if names else []

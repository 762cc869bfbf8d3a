"""The object words the robot understands: the rig's catalogue kinds, their plurals, synonyms and misspellings.

Every surface form (one or more words) maps to a catalogue kind and says whether it is plural.
Misspellings are matched by edit distance against single-word forms, with a budget that grows with
the word's length: short names (lime, pear, corn, kiwi) have too many real-word neighbours
("like", "peer", "born") to be corrected at all.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from functools import cache

from sim_rig.objects.catalogue import PRODUCE, REFERENCE_SHAPES

# Synonyms the catalogue does not carry itself (Kind.aliases are added to these).
SYNONYMS: dict[str, tuple[str, ...]] = {
    "zucchini": ("courgette", "baby marrow"),
    "corn": ("maize", "sweetcorn", "sweet corn", "corn cob", "corncob", "corn on the cob", "ear of corn"),
    "pepper": ("capsicum", "bell pepper", "sweet pepper", "paprika"),
    "kiwi": ("kiwifruit", "kiwi fruit"),
    "potato": ("spud",),
    "avocado": ("avo",),
    "tomato": ("cherry tomato",),
    "garlic": ("garlic bulb", "bulb of garlic"),
    "cube": ("rubber cube", "calibration cube", "block"),
    "sphere": ("rubber sphere", "ball", "rubber ball"),
    "cylinder": ("rubber cylinder",),
}

# How an answer names one / several of a kind, where the bare name reads oddly ("two corns").
DISPLAY: dict[str, tuple[str, str]] = {
    "corn": ("corn cob", "corn cobs"),
    "garlic": ("garlic bulb", "garlic bulbs"),
    "zucchini": ("zucchini", "zucchini"),
    "avocado": ("avocado", "avocados"),
}


def plurals(word: str) -> list[str]:
    """English plural forms of a noun ("tomato" → tomatoes, tomatos; "strawberry" → strawberries)."""
    if word.endswith("y") and len(word) > 1 and word[-2] not in "aeiou":
        return [word[:-1] + "ies"]
    if word.endswith(("s", "sh", "ch", "x", "z")):
        return [word + "es"]
    if word.endswith("o"):
        return [word + "es", word + "s"]
    return [word + "s"]


def _plural_phrase(phrase: str) -> list[str]:
    """Pluralise the head noun: the last word, or the first one of "ear of corn"."""
    words = phrase.split()
    if "of" in words:
        i = words.index("of") - 1
        return [" ".join([*words[:i], p, *words[i + 1:]]) for p in plurals(words[i])]
    return [" ".join([*words[:-1], p]) for p in plurals(words[-1])]


def edit_distance(a: str, b: str) -> int:
    """Optimal string alignment distance: insertions, deletions, substitutions and adjacent swaps."""
    rows = [list(range(len(b) + 1))]
    for i in range(1, len(a) + 1):
        row = [i] + [0] * len(b)
        for j in range(1, len(b) + 1):
            cost = a[i - 1] != b[j - 1]
            row[j] = min(rows[-1][j] + 1, row[j - 1] + 1, rows[-1][j - 1] + cost)
            if i > 1 and j > 1 and a[i - 1] == b[j - 2] and a[i - 2] == b[j - 1]:
                row[j] = min(row[j], rows[-2][j - 2] + 1)
        rows.append(row)
    return rows[-1][-1]


def typo_budget(name: str) -> int:
    """Edits allowed when correcting towards `name`: none for ≤ 4 letters, 1 up to 7, then 2."""
    return 0 if len(name) <= 4 else 1 if len(name) <= 7 else 2


@dataclass(frozen=True)
class Term:
    kind: str
    plural: bool


class Vocabulary:
    """Surface forms → kinds. `match` finds the longest exact form at a position; `correct` fixes typos."""

    def __init__(self, synonyms: Mapping[str, Iterable[str]]) -> None:
        self.kinds: tuple[str, ...] = tuple(synonyms)
        self.forms: dict[tuple[str, ...], Term] = {}
        self._budget: dict[str, int] = {}  # single-word form → edits allowed, from its singular's length
        for kind, words in synonyms.items():
            for singular in dict.fromkeys([kind, *words]):
                self._add(singular, Term(kind, plural=False), singular)
                for plural in _plural_phrase(singular):
                    self._add(plural, Term(kind, plural=True), singular)
        self.longest = max(len(form) for form in self.forms)

    def _add(self, phrase: str, term: Term, singular: str) -> None:
        self.forms.setdefault(tuple(phrase.split()), term)
        if " " not in phrase:
            self._budget.setdefault(phrase, typo_budget(singular))

    @classmethod
    @cache
    def default(cls) -> Vocabulary:
        """The rig's catalogue: every produce kind and reference object, with synonyms and aliases."""
        synonyms = {name: (*SYNONYMS.get(name, ()), *getattr(PRODUCE.get(name), "aliases", ()))
                    for name in (*PRODUCE, *REFERENCE_SHAPES)}
        return cls(synonyms)

    def match(self, tokens: list[str], start: int) -> tuple[Term, int] | None:
        """The longest exact form starting at `tokens[start]`, with the number of tokens it spans."""
        for length in range(min(self.longest, len(tokens) - start), 0, -1):
            term = self.forms.get(tuple(tokens[start:start + length]))
            if term is not None:
                return term, length
        return None

    def correct(self, token: str) -> Term | None:
        """The kind a misspelt word most likely means, or None when no form is within its typo budget."""
        best: tuple[int, str] | None = None
        for form, budget in self._budget.items():
            if budget == 0 or abs(len(form) - len(token)) > budget:
                continue
            distance = edit_distance(token, form)
            if distance <= budget and (best is None or distance < best[0]):
                best = (distance, form)
        return self.forms[(best[1],)] if best else None

    def noun(self, kind: str, count: int = 1) -> str:
        """How an answer names `count` of `kind`: "banana", "bananas", "corn cobs"."""
        one, many = DISPLAY.get(kind, (kind, _plural_phrase(kind)[0]))
        return one if count == 1 else many

    def help_text(self) -> str:
        return (
            "I can measure how hard, soft or ripe the fruit and vegetables on the table are, and tell you "
            "where each one is. Ask, for example: \"which banana is ripest?\", \"how hard are the lime and "
            "the apple?\", \"which of the two kiwis is softer?\" or \"how ripe is everything on the table?\". "
            f"I know: {', '.join(sorted(self.kinds))}."
        )

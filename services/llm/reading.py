"""Reading an answer back: the values it states, where it places them, which kinds it names.

Used by the fact checker (is an LLM's paragraph true to the facts?) and by the judge. A value is a
number in the text (the unit's "00" aside); a region phrase is a run of region words (front, back,
left, right, centre/center/middle) with at most `REGION_GAP` other words between them and no value.
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Sequence
from dataclasses import dataclass

from services.llm.facts import Fact
from services.llm.regions import Region
from services.llm.vocabulary import Vocabulary

_UNIT = re.compile(r"\bshore\s*(?:00|a)\b", re.IGNORECASE)
_WORD = re.compile(r"\d+(?:\.\d+)?|[a-z]+", re.IGNORECASE)
_SENTENCE = re.compile(r"(?<=[.!?])\s+")
ROW_WORDS = {"front": "front", "back": "back", "rear": "back"}
COLUMN_WORDS = {"left": "left", "right": "right"}
CENTRE_WORDS = frozenset({"centre", "center", "middle", "central"})
REGION_GAP = 2
MAX_PHRASES = 8  # per sentence: readings grow as 3^phrases
VALUE_TOLERANCE = 1.0  # Shore 00: a stated value within this of the fact is that fact's value (rounding)


@dataclass(frozen=True)
class Token:
    text: str
    value: float | None  # a stated number


@dataclass
class Phrase:
    """Region words read together: {"back", "left"}."""

    words: set[str]
    start: int  # token index of its first word


def sentences(text: str) -> list[str]:
    return [s for s in _SENTENCE.split(text.strip()) if s]


def tokens(text: str) -> list[Token]:
    text = _UNIT.sub(" unit ", text)  # "Shore 00" is the unit, not a value
    out = []
    for word in _WORD.findall(text):
        number = word[0].isdigit()
        out.append(Token(word.lower(), float(word) if number else None))
    return out


def values(text: str) -> list[float]:
    return [t.value for t in tokens(text) if t.value is not None]


def region_phrases(toks: list[Token]) -> list[Phrase]:
    phrases: list[Phrase] = []
    last = -REGION_GAP - 2
    for i, token in enumerate(toks):
        if token.value is not None:
            last = -REGION_GAP - 2  # a value ends a phrase
            continue
        word = ROW_WORDS.get(token.text) or COLUMN_WORDS.get(token.text) or (
            "centre" if token.text in CENTRE_WORDS else None)
        if word is None:
            continue
        if phrases and i - last <= REGION_GAP + 1:
            phrases[-1].words.add(word)
        else:
            phrases.append(Phrase({word}, i))
        last = i
    return phrases


def phrase_matches(words: set[str], region: Region) -> bool:
    """Does a region phrase say `region`? Its row and column words must be there and none opposite."""
    opposite = {"front": "back", "back": "front", "left": "right", "right": "left"}
    needed = {w for w in (region.row, region.column) if w != "centre"} or {"centre"}
    wrong = {opposite[w] for w in needed if w in opposite}
    if region.row == "centre" and region.column != "centre":
        wrong |= {"front", "back"}
    if region.column == "centre" and region.row != "centre":
        wrong |= {"left", "right"}
    return needed <= words and not (wrong & words)


def placed(text: str, facts: Sequence[Fact], tolerance: float = VALUE_TOLERANCE) -> set[int]:
    """Indices of the found facts whose value the text states together with their right region.

    Within a sentence each region phrase belongs to the value just before or just after it, and each
    value has at most one phrase: "68 Shore 00 at the back left and 84 at the front right" or "at the
    back left, one measures 68". Of the ways to read a sentence, the one that gives the most values a
    place wins (that is how a person reads it), then the one that fits the most facts.
    """
    found = [f for f in facts if f.region is not None]
    hits: set[int] = set()
    for part in sentences(text):
        toks = tokens(part)
        phrases = region_phrases(toks)[:MAX_PHRASES]
        positions = [i for i, t in enumerate(toks) if t.value is not None]
        options = []
        for phrase in phrases:
            before = [n for n, pos in enumerate(positions) if pos < phrase.start]
            after = [n for n, pos in enumerate(positions) if pos > phrase.start]
            options.append([None, *([before[-1]] if before else []), *([after[0]] if after else [])])
        best: tuple[int, set[int]] = (-1, set())
        for choice in itertools.product(*options):
            owners = [n for n in choice if n is not None]
            if len(owners) != len(set(owners)):
                continue  # a value with two places
            reading = set()
            for phrase, n in zip(phrases, choice, strict=True):
                value = toks[positions[n]].value if n is not None else None
                reading |= {f.index for f in found if value is not None and abs(value - f.shore00) <= tolerance
                            and f.region is not None and phrase_matches(phrase.words, f.region)}
            if (len(owners), len(reading)) > (best[0], len(best[1])):
                best = (len(owners), reading)
        hits |= best[1]
    return hits


def kinds_named(text: str, vocabulary: Vocabulary) -> set[str]:
    words = [t.text for t in tokens(text)]
    named = set()
    i = 0
    while i < len(words):
        found = vocabulary.match(words, i)
        if found:
            named.add(found[0].kind)
            i += found[1]
        else:
            i += 1
    return named

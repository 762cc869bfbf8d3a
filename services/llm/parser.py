"""Plain-language request → `AnalysisPlan`: which property, which intent, which objects and how many.

Deterministic and offline. The text is split into words; object names are found by the longest
catalogue form (plurals, synonyms) or, failing that, by edit distance; the words around a name give
its count ("two limes", "the lime", "which lime" → every lime in view); property words and their
degree ("ripest", "least ripe", "harder") give the property, the superlative's end and whether it is
a comparison. A word standing where an object's name would stand that is no known word ("the
durian") is an unknown object; text with no object, property, scene or measuring word is not a request.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Literal

from schemas.analysis import AnalysisPlan, ParseRejection, PlannedObject
from services.core.errors import BadRequest, NotFound
from services.llm.lexicon import (
    ADJECTIVES,
    DEGREE_WORDS,
    DETERMINERS,
    KNOWN_WORDS,
    MEASURE_VERBS,
    NUMBER_WORDS,
    PROPERTY_PHRASES,
    PROPERTY_WORDS,
    SCENE_WORDS,
    PropertyWord,
)
from services.llm.vocabulary import Vocabulary

_TOKEN = re.compile(r"[a-z]+(?:'[a-z]+)?|\d+|,")
_SINGULAR_ONLY = frozenset({"each", "every", "all", "any", "which", "whichever"})  # "which lime" → every lime
_LIST_JOINERS = frozenset({"and", "or", ",", "nor"})
_BE = frozenset({"is", "are", "was", "were"})


class NotARequest(BadRequest):
    """The text asks nothing the robot can do ("hello"); the message is the help text."""

    def __init__(self, rejection: ParseRejection) -> None:
        super().__init__(rejection.help, details=rejection.model_dump())
        self.rejection = rejection


class UnknownObject(NotFound):
    """The text names objects the robot does not know ("the durian")."""

    def __init__(self, rejection: ParseRejection) -> None:
        names = ", ".join(f"'{name}'" for name in rejection.unknown)
        super().__init__(f"I don't know {names}. I know: {', '.join(rejection.known)}.",
                         details=rejection.model_dump())
        self.rejection = rejection


def tokenize(text: str) -> list[str]:
    text = text.lower().replace("\u2019", "'").replace("-", " ")
    return _TOKEN.findall(re.sub(r"[:;]", ",", text))  # "the hardest: apple, pear" lists like commas


def singular(word: str) -> str:
    """A best-effort singular of an unknown noun, for messages ("durians" → "durian")."""
    if word.endswith("ies") and len(word) > 4:
        return word[:-3] + "y"
    if word.endswith("oes"):
        return word[:-2]
    if word.endswith("s") and not word.endswith(("ss", "us", "is")) and len(word) > 3:
        return word[:-1]
    return word


@dataclass
class _Mention:
    kind: str
    plural: bool
    start: int
    end: int  # one past the last token


@dataclass
class _Reading:
    """What one pass over the words found."""

    tokens: list[str]
    mentions: list[_Mention]
    properties: list[tuple[int, PropertyWord]]
    leftovers: list[int]  # indices of content words that are no known word


class Parser:
    def __init__(self, vocabulary: Vocabulary | None = None) -> None:
        self.vocabulary = vocabulary or Vocabulary.default()

    def parse(self, text: str) -> AnalysisPlan:
        reading = self._read(tokenize(text))
        unknown = self._unknown_objects(reading)
        prop = self._property(reading)
        signalled = prop is not None or any(t in SCENE_WORDS or t in MEASURE_VERBS for t in reading.tokens)
        if unknown and (reading.mentions or signalled):
            raise UnknownObject(self._rejection("unknown_object", unknown))
        if not reading.mentions and not self._asks_about_scene(reading, prop):
            raise NotARequest(self._rejection("not_a_request", []))
        objects = self._objects(reading)
        graded = prop is not None and prop.degree != "base"
        if graded:
            intent = "superlative"
        elif not objects:
            intent = "all"
        elif len(objects) == 1 and objects[0].count == 1:
            intent = "single"
        else:
            intent = "multiple"
        return AnalysisPlan(property=prop.property if prop else "hardness", intent=intent, objects=objects,
                            superlative=prop.end if graded else None,
                            comparative=bool(graded and prop.degree == "comparative"))

    # --- one pass over the words -----------------------------------------------------------------
    def _read(self, tokens: list[str]) -> _Reading:
        reading = _Reading(tokens, [], [], [])
        i = 0
        while i < len(tokens):
            phrase = next((p for p in PROPERTY_PHRASES if tuple(tokens[i:i + len(p)]) == p), None)
            if phrase is not None:
                reading.properties.append((i, PROPERTY_PHRASES[phrase]))
                i += len(phrase)
                continue
            found = self.vocabulary.match(tokens, i)
            if found is not None and found[0].kind == "orange" and self.vocabulary.match(tokens, i + found[1]):
                i += 1  # "the orange pepper": a colour here, not the fruit
                continue
            if found is not None:
                term, length = found
                reading.mentions.append(_Mention(term.kind, term.plural, i, i + length))
                i += length
                continue
            token = tokens[i]
            if token in PROPERTY_WORDS:
                word = PROPERTY_WORDS[token]
                before = tokens[i - 1] if i else ""
                if word.degree == "base" and before in DEGREE_WORDS:
                    word = word.graded(*DEGREE_WORDS[before])
                reading.properties.append((i, word))
            elif token not in KNOWN_WORDS and not token.isdigit():
                term = self.vocabulary.correct(token)
                if term is not None:
                    reading.mentions.append(_Mention(term.kind, term.plural, i, i + 1))
                else:
                    reading.leftovers.append(i)
            i += 1
        return reading

    @staticmethod
    def _property(reading: _Reading) -> PropertyWord | None:
        """The first graded property word ("ripest", "least hard") wins over base words ("ripe")."""
        words = [w for _, w in reading.properties]
        return next((w for w in words if w.degree != "base"), words[0] if words else None)

    @staticmethod
    def _asks_about_scene(reading: _Reading, prop: PropertyWord | None) -> bool:
        """No object named: a request about everything, or not a request at all."""
        tokens = reading.tokens
        if any(t in SCENE_WORDS for t in tokens) or (prop is not None and prop.degree != "base"):
            return True
        # "how ripe?", "analyse": a property or measuring verb, and no word we do not understand
        return (prop is not None or any(t in MEASURE_VERBS for t in tokens)) and not reading.leftovers

    # --- objects, counts, unknown names ---------------------------------------------------------------
    def _objects(self, reading: _Reading) -> list[PlannedObject]:
        counts: dict[str, int | None] = {}
        for n, mention in enumerate(reading.mentions):
            count = self._count(reading.tokens, mention)
            until = reading.mentions[n + 1].start if n + 1 < len(reading.mentions) else len(reading.tokens)
            if count is not None and self._another_one(reading.tokens[mention.end:until]):
                count += 1  # "the banana on the left or the one on the right"
            if mention.kind in counts:
                previous = counts[mention.kind]
                counts[mention.kind] = None if previous is None or count is None else previous + count
            else:
                counts[mention.kind] = count
        return [PlannedObject(kind=kind, count=count) for kind, count in counts.items()]

    @staticmethod
    def _another_one(tokens: list[str]) -> bool:
        """After an object's name: "… or the one on the right", "… and the other one"."""
        return any(a in _LIST_JOINERS and b in ("the", "that", "this") and c in ("one", "other")
                   for a, b, c in zip(tokens, tokens[1:], tokens[2:], strict=False))

    @staticmethod
    def _before(tokens: list[str], index: int) -> int:
        """Index of the word before `index`, skipping up to three adjectives ("the two big yellow …")."""
        j = index - 1
        while j >= 0 and tokens[j] in ADJECTIVES and index - j <= 3:
            j -= 1
        return j

    def _count(self, tokens: list[str], mention: _Mention) -> int | None:
        j = self._before(tokens, mention.start)
        word = tokens[j] if j >= 0 else ""
        if word.isdigit():
            return int(word)
        if word == "of" and j > 0 and tokens[j - 1] in ("pair", "couple"):
            return 2
        if word in NUMBER_WORDS and word not in ("pair", "couple"):
            return NUMBER_WORDS[word]
        graded = word in DEGREE_WORDS or (word in PROPERTY_WORDS and PROPERTY_WORDS[word].degree != "base")
        if graded:  # "the ripest banana", "the least ripe avocado": the one among all of them
            return None
        if mention.plural or word in _SINGULAR_ONLY:
            return None
        if word == "the" and j >= 2 and tokens[j - 1] == "of" and tokens[j - 2] in _SINGULAR_ONLY | {"one"}:
            return None  # "which of the garlic": a mass noun standing for all of it
        return 1

    def _unknown_objects(self, reading: _Reading) -> list[str]:
        tokens = reading.tokens
        names: dict[str, None] = {}
        taken = {m.end - 1 for m in reading.mentions}  # last token of each object name, for lists
        for index in reading.leftovers:
            j = self._before(tokens, index)
            before = tokens[j] if j >= 0 else ""
            after = tokens[index + 1] if index + 1 < len(tokens) else ""
            in_place = (before in DETERMINERS or before.isdigit()
                        or (before in _LIST_JOINERS and (j - 1 in taken or j - 1 in reading.leftovers))
                        or (before in _BE and (after in PROPERTY_WORDS or tokens[max(j - 1, 0)] in PROPERTY_WORDS)))
            if in_place:
                taken.add(index)
                name = singular(tokens[index])
                names[f"{name} fruit" if after in ("fruit", "fruits") else name] = None
        return list(names)

    def _rejection(self, reason: Literal["not_a_request", "unknown_object"], unknown: list[str]) -> ParseRejection:
        return ParseRejection(reason=reason, unknown=unknown, known=sorted(self.vocabulary.kinds),
                              help=self.vocabulary.help_text())

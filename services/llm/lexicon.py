"""The words of a request that are not object names: properties, degrees, counts, scene words, grammar.

A word in none of these sets and not an object name is a "content word" the parser does not know;
where it stands in an object's place ("the durian") it is reported as an unknown object.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

Property = Literal["hardness", "softness", "ripeness"]
End = Literal["most", "least"]


@dataclass(frozen=True)
class PropertyWord:
    property: Property
    degree: Literal["base", "comparative", "superlative"] = "base"
    end: End = "most"  # for comparative/superlative words: which end ("unripest" → ripeness least)
    inverse: bool = False  # "most unripe" means the least ripe

    def graded(self, degree: Literal["comparative", "superlative"], end: End) -> PropertyWord:
        """This word after a degree word: "least ripe", "most unripe" (→ ripeness least)."""
        flipped: End = ("least" if end == "most" else "most") if self.inverse else end
        return PropertyWord(self.property, degree, flipped)


def _family(prop: Property, base: list[str], comparative: list[str], superlative: list[str],
            end: End = "most") -> dict[str, PropertyWord]:
    words = {w: PropertyWord(prop) for w in base}
    words |= {w: PropertyWord(prop, "comparative", end) for w in comparative}
    words |= {w: PropertyWord(prop, "superlative", end) for w in superlative}
    return words


PROPERTY_WORDS: dict[str, PropertyWord] = {
    **_family("hardness", ["hard", "hardness", "firm", "firmness", "stiff", "stiffness", "shore", "durometer",
                           "solid", "tough", "crisp"],
              ["harder", "firmer", "stiffer", "tougher"], ["hardest", "firmest", "stiffest", "toughest"]),
    **_family("softness", ["soft", "softness", "squishy", "squishiness", "mushy", "tender", "squashy"],
              ["softer", "squishier", "mushier", "squashier"], ["softest", "squishiest", "mushiest", "squashiest"]),
    **_family("ripeness", ["ripe", "ripeness", "overripe", "ripened", "mature", "ready"], ["riper"], ["ripest"]),
    "unripe": PropertyWord("ripeness", inverse=True), "underripe": PropertyWord("ripeness", inverse=True),
    **_family("ripeness", [], ["greener"], ["greenest", "unripest"], end="least"),
}

# "most ripe", "less soft": the degree word that precedes a base property word.
DEGREE_WORDS: dict[str, tuple[Literal["comparative", "superlative"], End]] = {
    "most": ("superlative", "most"), "more": ("comparative", "most"),
    "least": ("superlative", "least"), "less": ("comparative", "least"),
}

# Multi-word phrases that carry a property and a degree ("ready to eat", "eat first").
PROPERTY_PHRASES: dict[tuple[str, ...], PropertyWord] = {
    ("ready", "to", "eat"): PropertyWord("ripeness"),
    ("eat", "first"): PropertyWord("ripeness", "superlative", "most"),
    ("most", "ready"): PropertyWord("ripeness", "superlative", "most"),
    ("least", "ready"): PropertyWord("ripeness", "superlative", "least"),
}

def _words(text: str) -> frozenset[str]:
    return frozenset(text.split())


NUMBER_WORDS: dict[str, int] = {
    "one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7, "eight": 8, "nine": 9,
    "ten": 10, "both": 2, "pair": 2, "couple": 2,
}

# Words that put the next noun in an object's place ("the durian", "two durians", "of durians").
DETERMINERS = _words(
    "the a an this that these those my your our their his her its each every both any some all of which one two "
    "three four five six seven eight nine ten pair couple")

# Adjectives that may stand between a determiner and the object's name ("the two yellow bananas").
ADJECTIVES = _words(
    "yellow green red brown black white purple big small large little tiny huge long short round whole entire "
    "fresh old new left right front back middle centre center rear leftmost rightmost frontmost first second "
    "third last other same nearest closest farthest furthest nearby spotted single individual remaining"
) | frozenset(w for w, p in PROPERTY_WORDS.items() if p.degree == "base")

# Words that stand for "everything in the scene" when no object is named.
SCENE_WORDS = _words(
    "everything all anything fruit fruits vegetable vegetables veg veggies produce object objects item items "
    "thing things table scene stuff workspace")

# Verbs that ask the robot to measure, even without a property word ("analyse all the fruit").
MEASURE_VERBS = _words(
    "analyse analyze analysis analyses check measure test assess evaluate examine inspect press touch feel probe "
    "scan rank compare estimate determine rate sort squeeze poke grade judge find locate identify")

# Grammar and politeness: never object names, never a sign of a request on their own.
FUNCTION_WORDS = _words(
    "how what which who whose where when why is are was were be been being am do does did can could would will "
    "should shall may might must please kindly tell me us show give let know say i you we it they them him "
    "there here then than and or but nor not no yes so very quite really just still too also only even ever "
    "on in at to from by with without for about near next beside between among amongst under over above below "
    "behind up down out off into onto through whether if as same such much many few lot lots bit kind sort "
    "type get got have has had its it's i'd i'm you're that's what's which's there's let's don't doesn't isn't "
    "aren't one ones mine yours per each other another further farther side end top bottom position place "
    "spot location located lying sitting placed put now currently today right left front back middle centre "
    "center rear ready eat eaten eating hello hi hey thanks thank cheers ok okay want wish need like see look "
    "looks seem seems appear appears hardness value values level levels reading readings number score scale "
    "units unit robot arm sensor gelsight camera hand degree degrees compared comparison versus vs either "
    "neither whichever whatever any some all every each both these those this the a an my your our their "
    "report summary overview status update info information details result results")

# Places and groupings around the objects ("the banana in the bowl", "a bunch of bananas").
PLACE_WORDS = _words(
    "bowl plate basket tray dish board counter shelf desk mat corner edge kitchen bag crate pile row group bunch "
    "heap set collection line sides")

SIGNAL_WORDS = frozenset(PROPERTY_WORDS) | SCENE_WORDS | MEASURE_VERBS
KNOWN_WORDS = (FUNCTION_WORDS | PLACE_WORDS | ADJECTIVES | SIGNAL_WORDS | frozenset(NUMBER_WORDS) | DETERMINERS
               | frozenset(DEGREE_WORDS) | frozenset(w for p in PROPERTY_PHRASES for w in p))

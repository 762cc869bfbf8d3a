"""The request parser: phrasings with the plan each one must give, unknown objects, and non-requests."""

from __future__ import annotations

import pytest

from schemas.analysis import AnalysisPlan, PlannedObject
from services.core.errors import BadRequest, NotFound
from services.llm.parser import NotARequest, Parser, UnknownObject
from sim_rig.objects.catalogue import PRODUCE

PARSER = Parser()


def plan(prop: str, intent: str, *objects: str, end: str | None = None, comparative: bool = False) -> AnalysisPlan:
    """`plan("ripeness", "superlative", "banana", end="most")`; objects as "kind" (every one) or "kind:2"."""
    planned = []
    for spec in objects:
        kind, _, count = spec.partition(":")
        planned.append(PlannedObject(kind=kind, count=int(count) if count else None))
    return AnalysisPlan(property=prop, intent=intent, objects=planned, superlative=end,  # type: ignore[arg-type]
                        comparative=comparative)


PHRASINGS: list[tuple[str, AnalysisPlan]] = [
    # Sc1: one named object
    ("how hard is the lime?", plan("hardness", "single", "lime:1")),
    ("How hard is the lime?", plan("hardness", "single", "lime:1")),
    ("is the banana ripe?", plan("ripeness", "single", "banana:1")),
    ("Is this avocado ripe yet?", plan("ripeness", "single", "avocado:1")),
    ("how soft is the peach", plan("softness", "single", "peach:1")),
    ("how firm is the apple?", plan("hardness", "single", "apple:1")),
    ("check the mango", plan("hardness", "single", "mango:1")),
    ("measure the hardness of the potato", plan("hardness", "single", "potato:1")),
    ("tell me how ripe the tomato is", plan("ripeness", "single", "tomato:1")),
    ("what is the hardness of the carrot?", plan("hardness", "single", "carrot:1")),
    ("please analyse the pear", plan("hardness", "single", "pear:1")),
    ("please analyze the pear", plan("hardness", "single", "pear:1")),
    ("can you feel whether the kiwi is soft?", plan("softness", "single", "kiwi:1")),
    ("is the lemon ripe", plan("ripeness", "single", "lemon:1")),
    ("how ripe is the orange?", plan("ripeness", "single", "orange:1")),
    ("is the strawberry overripe?", plan("ripeness", "single", "strawberry:1")),
    ("how hard is the garlic", plan("hardness", "single", "garlic:1")),
    ("is the corn fresh", plan("hardness", "single", "corn:1")),
    ("how soft is the pepper?", plan("softness", "single", "pepper:1")),
    ("how firm is the zucchini", plan("hardness", "single", "zucchini:1")),
    ("how hard is the rubber cube?", plan("hardness", "single", "cube:1")),
    ("press the sphere", plan("hardness", "single", "sphere:1")),
    ("how hard is one lime", plan("hardness", "single", "lime:1")),
    ("is the yellow banana soft?", plan("softness", "single", "banana:1")),
    ("is the orange pepper soft?", plan("softness", "single", "pepper:1")),
    ("is the banana on the left ripe?", plan("ripeness", "single", "banana:1")),
    ("how ripe is the banana in the bowl?", plan("ripeness", "single", "banana:1")),
    ("which of the bunch of bananas is ripest?", plan("ripeness", "superlative", "banana", end="most")),
    ("what's the Shore hardness of the apple?", plan("hardness", "single", "apple:1")),
    ("is the big tomato ready to eat?", plan("ripeness", "single", "tomato:1")),
    # synonyms and aliases
    ("how firm is the courgette?", plan("hardness", "single", "zucchini:1")),
    ("is the maize hard?", plan("hardness", "single", "corn:1")),
    ("how soft is the capsicum", plan("softness", "single", "pepper:1")),
    ("is the bell pepper soft?", plan("softness", "single", "pepper:1")),
    ("how hard is the corn on the cob", plan("hardness", "single", "corn:1")),
    ("is the kiwifruit ripe?", plan("ripeness", "single", "kiwi:1")),
    ("how ripe is the kiwi fruit?", plan("ripeness", "single", "kiwi:1")),
    ("how hard is the spud", plan("hardness", "single", "potato:1")),
    ("how firm are the courgettes?", plan("hardness", "multiple", "zucchini")),
    ("how hard is the sweet corn?", plan("hardness", "single", "corn:1")),
    # misspellings
    ("is the bananna ripe?", plan("ripeness", "single", "banana:1")),
    ("how soft is the tomatoe", plan("softness", "single", "tomato:1")),
    ("is the avacado ripe?", plan("ripeness", "single", "avocado:1")),
    ("how hard is the strawbery", plan("hardness", "single", "strawberry:1")),
    ("how firm is the zuchini?", plan("hardness", "single", "zucchini:1")),
    ("is the lemmon ripe?", plan("ripeness", "single", "lemon:1")),
    ("how hard is the carot", plan("hardness", "single", "carrot:1")),
    ("how ripe is the appel?", plan("ripeness", "single", "apple:1")),
    ("are the potatos hard?", plan("hardness", "multiple", "potato")),
    ("which bananna is ripest", plan("ripeness", "superlative", "banana", end="most")),
    ("how ripe are the tomatoes and the avacados", plan("ripeness", "multiple", "tomato", "avocado")),
    ("is the orenge soft", plan("softness", "single", "orange:1")),
    ("how hard is the garlick", plan("hardness", "single", "garlic:1")),
    # plurals and counts
    ("how ripe are the bananas?", plan("ripeness", "multiple", "banana")),
    ("how soft are the tomatoes?", plan("softness", "multiple", "tomato")),
    ("are the strawberries overripe?", plan("ripeness", "multiple", "strawberry")),
    ("how hard are the peaches", plan("hardness", "multiple", "peach")),
    ("how hard are the two limes?", plan("hardness", "multiple", "lime:2")),
    ("check the 3 apples", plan("hardness", "multiple", "apple:3")),
    ("measure two limes", plan("hardness", "multiple", "lime:2")),
    ("how ripe are both mangoes?", plan("ripeness", "multiple", "mango:2")),
    ("how firm are the four potatoes", plan("hardness", "multiple", "potato:4")),
    ("analyse the pair of kiwis", plan("hardness", "multiple", "kiwi:2")),
    ("are the 2 avocados ripe", plan("ripeness", "multiple", "avocado:2")),
    ("how hard are all the carrots", plan("hardness", "multiple", "carrot")),
    ("test every pear", plan("hardness", "multiple", "pear")),
    ("how ripe are the three yellow bananas?", plan("ripeness", "multiple", "banana:3")),
    ("are the lemons ripe?", plan("ripeness", "multiple", "lemon")),
    ("how soft are the mangos", plan("softness", "multiple", "mango")),
    ("how hard are the cubes?", plan("hardness", "multiple", "cube")),
    ("check the banana on the left and the banana on the right", plan("hardness", "multiple", "banana:2")),
    ("which banana is ripe?", plan("ripeness", "multiple", "banana")),
    ("is the avocado ready?", plan("ripeness", "single", "avocado:1")),
    ("which is riper, the banana on the left or the one on the right?",
     plan("ripeness", "superlative", "banana:2", end="most", comparative=True)),
    ("is the lime ripe, and the other one?", plan("ripeness", "multiple", "lime:2")),
    ("which of these is the hardest: apple, pear, potato?",
     plan("hardness", "superlative", "apple:1", "pear:1", "potato:1", end="most")),
    ("give me a ripeness report", plan("ripeness", "all")),
    # several named kinds (Sc3)
    ("how hard are the lime, the apple and the banana?",
     plan("hardness", "multiple", "lime:1", "apple:1", "banana:1")),
    ("how ripe are the banana, the lime and the lemon?",
     plan("ripeness", "multiple", "banana:1", "lime:1", "lemon:1")),
    ("compare the maize and the capsicum", plan("hardness", "multiple", "corn:1", "pepper:1")),
    ("how soft are the tomato and the peach", plan("softness", "multiple", "tomato:1", "peach:1")),
    ("analyse the apple, pear and orange", plan("hardness", "multiple", "apple:1", "pear:1", "orange:1")),
    ("measure the kiwis and the strawberries", plan("hardness", "multiple", "kiwi", "strawberry")),
    ("how firm are the potato and the two carrots?", plan("hardness", "multiple", "potato:1", "carrot:2")),
    ("are the avocado and the mango ripe?", plan("ripeness", "multiple", "avocado:1", "mango:1")),
    ("tell me the hardness of the lime, lemon, and orange",
     plan("hardness", "multiple", "lime:1", "lemon:1", "orange:1")),
    ("how hard are the apples and oranges", plan("hardness", "multiple", "apple", "orange")),
    # superlatives (Sc2)
    ("which banana is ripest?", plan("ripeness", "superlative", "banana", end="most")),
    ("which banana is the ripest?", plan("ripeness", "superlative", "banana", end="most")),
    ("which is the ripest banana?", plan("ripeness", "superlative", "banana", end="most")),
    ("which lime is the softest", plan("softness", "superlative", "lime", end="most")),
    ("which apple is firmest?", plan("hardness", "superlative", "apple", end="most")),
    ("which is the hardest potato", plan("hardness", "superlative", "potato", end="most")),
    ("which avocado is the least ripe?", plan("ripeness", "superlative", "avocado", end="least")),
    ("find the least ripe mango", plan("ripeness", "superlative", "mango", end="least")),
    ("which is the most ripe tomato", plan("ripeness", "superlative", "tomato", end="most")),
    ("which peach is the most unripe?", plan("ripeness", "superlative", "peach", end="least")),
    ("which pear is the least hard", plan("hardness", "superlative", "pear", end="least")),
    ("which of the kiwis is the least soft", plan("softness", "superlative", "kiwi", end="least")),
    ("which of the bananas is most ready to eat?", plan("ripeness", "superlative", "banana", end="most")),
    ("which banana should I eat first?", plan("ripeness", "superlative", "banana", end="most")),
    ("which strawberries are softest", plan("softness", "superlative", "strawberry", end="most")),
    ("which of the two limes is the ripest?", plan("ripeness", "superlative", "lime:2", end="most")),
    ("find the greenest banana", plan("ripeness", "superlative", "banana", end="least")),
    ("which is the stiffest carrot?", plan("hardness", "superlative", "carrot", end="most")),
    # comparatives
    ("which is harder, the apple or the pear?",
     plan("hardness", "superlative", "apple:1", "pear:1", end="most", comparative=True)),
    ("which of the two kiwis is softer?", plan("softness", "superlative", "kiwi:2", end="most", comparative=True)),
    ("which banana is riper?", plan("ripeness", "superlative", "banana", end="most", comparative=True)),
    ("is the lime harder than the lemon?",
     plan("hardness", "superlative", "lime:1", "lemon:1", end="most", comparative=True)),
    ("which tomato is less ripe", plan("ripeness", "superlative", "tomato", end="least", comparative=True)),
    ("which of the 2 peaches is firmer", plan("hardness", "superlative", "peach:2", end="most", comparative=True)),
    ("which avocado is more ripe?", plan("ripeness", "superlative", "avocado", end="most", comparative=True)),
    ("which potato is less hard", plan("hardness", "superlative", "potato", end="least", comparative=True)),
    # everything in the scene (Sc4)
    ("how ripe is everything on the table?", plan("ripeness", "all")),
    ("analyse all the fruit", plan("hardness", "all")),
    ("analyze all the fruits", plan("hardness", "all")),
    ("how hard are the objects on the table?", plan("hardness", "all")),
    ("check all the vegetables", plan("hardness", "all")),
    ("measure everything", plan("hardness", "all")),
    ("how soft is the produce?", plan("softness", "all")),
    ("what is ripe on the table?", plan("ripeness", "all")),
    ("which fruit is the ripest?", plan("ripeness", "superlative", end="most")),
    ("which is the hardest object?", plan("hardness", "superlative", end="most")),
    ("which is the softest?", plan("softness", "superlative", end="most")),
    ("rank all the items by hardness", plan("hardness", "all")),
    ("is anything on the table ripe?", plan("ripeness", "all")),
    ("how ripe?", plan("ripeness", "all")),
]


def test_there_are_at_least_a_hundred_phrasings() -> None:
    assert len(PHRASINGS) >= 100
    assert len({text for text, _ in PHRASINGS}) == len(PHRASINGS)


@pytest.mark.parametrize(("text", "expected"), PHRASINGS, ids=[t for t, _ in PHRASINGS])
def test_phrasing_gives_its_plan(text: str, expected: AnalysisPlan) -> None:
    assert PARSER.parse(text) == expected


def test_every_catalogue_kind_and_its_plural_is_understood() -> None:
    assert "orange" in PRODUCE and len(PRODUCE) == 18
    for kind in PRODUCE:
        assert PARSER.parse(f"how hard is the {kind}?").objects == [PlannedObject(kind=kind, count=1)]
        plural = PARSER.vocabulary.noun(kind, 2).split()[-1] if kind not in ("corn", "garlic") else kind
        assert PARSER.parse(f"how hard are the {plural}?").objects[0].kind == kind


@pytest.mark.parametrize(("text", "unknown"), [
    ("how ripe is the durian?", ["durian"]),
    ("how ripe are durians", ["durian"]),
    ("is the dragon fruit soft?", ["dragon fruit"]),
    ("how hard are the lime and the melon?", ["melon"]),
    ("which papaya is ripest", ["papaya"]),
    ("measure the broccoli and the cauliflower", ["broccoli", "cauliflower"]),
    ("how firm is my eggplant", ["eggplant"]),
])
def test_unknown_objects_are_a_typed_error_naming_them_and_the_known_kinds(text: str, unknown: list[str]) -> None:
    with pytest.raises(UnknownObject) as caught:
        PARSER.parse(text)
    error = caught.value
    assert isinstance(error, NotFound) and error.code == "not_found"
    assert error.details["reason"] == "unknown_object"
    assert error.details["unknown"] == unknown
    assert "banana" in error.details["known"] and "orange" in error.details["known"]
    assert all(f"'{name}'" in error.message for name in unknown) and "I know: apple" in error.message


@pytest.mark.parametrize("text", ["hello", "Hello!", "what can you do?", "thanks", "help", "how are you?",
                                  "tell me a joke", "the weather is nice today", "how hard is it to learn python",
                                  "ok", "who are you"])
def test_text_that_is_not_a_request_gives_the_help_text(text: str) -> None:
    with pytest.raises(NotARequest) as caught:
        PARSER.parse(text)
    error = caught.value
    assert isinstance(error, BadRequest) and error.code == "bad_request"
    assert error.details["reason"] == "not_a_request"
    assert error.message == error.details["help"]
    assert "which banana is ripest?" in error.message and "I know:" in error.message


def test_misspellings_are_corrected_only_within_their_budget() -> None:
    vocabulary = PARSER.vocabulary
    assert vocabulary.correct("bananna").kind == "banana"  # type: ignore[union-attr]
    assert vocabulary.correct("tomatoe").kind == "tomato"  # type: ignore[union-attr]
    assert vocabulary.correct("avacado").kind == "avocado"  # type: ignore[union-attr]
    for real_word in ("like", "time", "peer", "born", "melon", "lemonade"):
        assert vocabulary.correct(real_word) is None, real_word

"""Regions, ripeness and the embedded writer against the seed's ten answer rules."""

from __future__ import annotations

import re

import pytest

from schemas.base import Vector3
from services.llm.facts import facts_of
from services.llm.regions import region_of
from services.llm.ripeness import interpret
from services.llm.writer import RulesWriter
from tests.services.llm.facts_helpers import missing, request, seen

WRITER = RulesWriter()


def write(question: str, *reports) -> str:  # noqa: ANN002
    req = request(question, *reports)
    return WRITER.write(req.question, req.plan, facts_of(req.objects))


@pytest.mark.parametrize(("x", "y", "name"), [
    (-171, -521, "back left"), (-170, -520, "centre"), (-20, -400, "centre"), (-19, -399, "front right"),
    (-250, -450, "back centre"), (-100, -600, "centre left"), (50, -450, "front centre"), (0, -300, "front right"),
    (-300, -350, "back right"), (-100, -300, "centre right"),
])
def test_regions_follow_the_seed_thresholds_in_millimetres(x: float, y: float, name: str) -> None:
    assert region_of(Vector3(x=x / 1000, y=y / 1000)).name == name


@pytest.mark.parametrize(("kind", "shore00", "label"), [
    ("banana", 60, "ripe"), ("banana", 75, "ripe"), ("banana", 84, "firmer than ideal, unripe"),
    ("banana", 45, "softer than ideal, overripe"), ("banana", 76, "firmer than ideal"),
    ("lime", 65, "ripe"), ("lime", 80, "ripe"), ("lime", 86, "firmer than ideal, unripe"),
    ("lemon", 64, "softer than ideal"), ("potato", 91, "fresh"), ("potato", 80, "old"),
    ("avocado", 40, "softer than ideal, overripe"), ("orange", 60, "overripe"),
])
def test_ripeness_uses_the_seed_ranges_and_the_catalogue_stages(kind: str, shore00: float, label: str) -> None:
    ripeness = interpret(kind, shore00)
    assert ripeness is not None and ripeness.label == label


def test_reference_objects_get_no_ripeness() -> None:
    assert interpret("cube", 70) is None


def test_superlative_is_answered_explicitly_after_the_overview() -> None:
    text = write("which banana is ripest?", seen("banana", 0, -600, 68), seen("banana", -200, -350, 84))
    assert text.startswith("I found two bananas. The ripest banana is the one at the front left.")
    assert "68 Shore 00 at the front left (ripe)" in text and "84 Shore 00 at the back right" in text
    assert "the one at the front left is the most ready to eat" in text.lower()


def test_least_ripe_and_softest_pick_the_other_end() -> None:
    bananas = (seen("banana", 0, -600, 68), seen("banana", -200, -350, 84))
    assert "The least ripe banana is the one at the back right" in write("which banana is least ripe?", *bananas)
    assert "The softest banana is the one at the front left" in write("which banana is the softest?", *bananas)
    assert "The hardest banana is the one at the back right" in write("which banana is the hardest?", *bananas)


def test_a_comparison_of_two_of_one_kind() -> None:
    text = write("which of the two kiwis is softer?", seen("kiwi", -250, -600, 52), seen("kiwi", -100, -300, 78))
    assert "Of the two kiwis, the one at the back left is softer." in text


def test_hardness_is_compared_across_kinds_but_ripeness_is_not() -> None:
    hard = write("which is harder, the apple or the pear?", seen("apple", -100, -600, 85), seen("pear", -120, -300, 62))
    assert "The apple at the centre left is harder than the pear at the centre right." in hard
    ripe = write("which is riper, the banana or the lime?", seen("banana", -100, -600, 68), seen("lime", 0, -300, 70))
    assert "only compare ripeness within one kind" in ripe
    assert "riper" not in ripe.lower().replace("which is riper", "")


def test_close_values_are_not_over_interpreted() -> None:
    text = write("which banana is ripest?", seen("banana", 0, -600, 68), seen("banana", -200, -350, 69))
    assert "about equally ripe" in text and "both are ripe" in text.lower()


def test_objects_not_found_are_reported_last_without_place_or_value() -> None:
    text = write("how hard are the lime, the apple and the banana?", seen("lime", -100, -450, 70),
                 seen("apple", 50, -300, 88), missing("banana"))
    last = text.split(". ")[-1]
    assert last == "I could not find the banana in the scene."
    assert text.startswith("I found a lime and an apple.")
    assert "The lime in the centre measures 70 Shore 00, which is ripe." in text


def test_nothing_found_and_fewer_than_asked() -> None:
    assert write("is the mango ripe?", missing("mango")) == "I could not find the mango in the scene."
    text = write("how ripe are the 3 apples", seen("apple", -100, -450, 80), seen("apple", 0, -300, 81))
    assert "You asked about three apples, but I found only two." in text


def test_two_of_a_kind_in_one_region_are_told_apart() -> None:
    text = write("how ripe are the bananas?", seen("banana", -250, -600, 68), seen("banana", -240, -540, 84))
    assert "68 Shore 00 at the back left (leftmost, ripe)" in text
    assert "84 Shore 00 at the back left (rightmost, firmer than ideal, unripe)" in text


def test_the_rules_hold_for_a_full_scene() -> None:
    reports = [seen("banana", -100, -450, 70), seen("potato", 50, -300, 90), seen("banana", 30, -350, 85),
               seen("banana", -300, -650, 45), seen("strawberry", -50, -500, 45), seen("lime", -200, -380, 72)]
    text = write("how ripe is everything on the table?", *reports)
    assert "\n" not in text and "HA" not in text  # one paragraph, the unit is Shore 00
    assert not re.search(r"-?\d{3}\s*mm|x\s*=|y\s*=", text)  # no coordinates
    for report in reports:
        assert f"{report.shore00:.0f} Shore 00" in text
    assert "probably none" not in text and "the one in the centre is the most ready to eat" in text.lower()
    assert max(len(s.split()) for s in text.split(". ")) <= 40


def test_a_position_on_a_threshold_stays_on_its_side_despite_floating_point() -> None:
    x, y = 0.05 - (0.05 + 0.17), -0.52  # x = -0.17000000000000004 m: on the centre side of -170 mm
    assert x * 1000 < -170
    assert region_of(Vector3(x=x, y=y)).name == "centre"

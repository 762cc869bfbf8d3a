"""The produce catalogue: shape, size, colour and ripeness → Shore 00 for every kind the rig can place.

Shore 00 bands per ripeness stage. Rationale: fruit firmness (penetrometer force, or durometer
readings on the skin) falls monotonically as fruit ripens and tissue softens; we keep that order,
keep neighbouring stages of one kind apart by ≥ 2 Shore 00 so a good sensor can rank them, and keep
the bands TactEx's answer rules call ripe (seed appendix C: banana 60–75, lime and lemon 65–80).
Firm vegetables (potato, carrot, garlic) sit near the top of the 00 scale, soft berries near the
bottom. Stages with no biological meaning for a kind (a potato does not ripen) describe freshness.
Reference objects (rubber cubes, spheres, cylinders) have an exact, user-given Shore 00, like
TactEx's calibration cubes at 62–88.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

Shape = Literal["revolve", "banana", "box", "cylinder"]


class CatalogueError(ValueError):
    """An unknown kind or ripeness stage (a ValueError, so scene validation reports it per field)."""


@dataclass(frozen=True)
class Stage:
    name: str
    shore00: tuple[float, float]
    rgb: tuple[float, float, float]  # base colour, 0..1
    spots: float = 0.0  # density of darker speckles (ripe banana spots, russeting)


@dataclass(frozen=True)
class Kind:
    """One kind of object. `length_mm` is along the object's long axis, `width_mm` across it."""

    name: str
    shape: Shape
    length_mm: tuple[float, float]
    width_mm: tuple[float, float]
    stages: tuple[Stage, ...]
    profile: str = "ellipsoid"  # for `revolve`: the radius profile along the axis (see geometry.py)
    lobes: int = 0  # radial bumps (bell pepper lobes)
    lying: bool = True  # long axis horizontal on the table
    flat_base: float = 0.0  # standing kinds: bottom fraction of the length flattened into a base (geometry.revolve)
    density: float = 950.0  # kg/m³
    aliases: tuple[str, ...] = field(default=())

    def stage(self, name: str | None) -> Stage:
        if name is None:
            return self.stages[len(self.stages) // 2]
        for stage in self.stages:
            if stage.name == name:
                return stage
        raise CatalogueError(f"{self.name} has no ripeness stage {name!r}; stages: {[s.name for s in self.stages]}")


# A standing revolved mesh otherwise rests on its bottom pole vertex, a point 3 mm below its first ring:
# it balanced there a second or two, then tipped and rolled (a settled orange went 60 mm in 15 s, away
# from where the camera had seen it). Real fruit flatten a little under their weight.
STANDING_BASE = 0.05


def _k(name: str, shape: Shape, length: tuple[float, float], width: tuple[float, float],
       stages: list[tuple[str, float, float, tuple[float, float, float], float]], **kw: object) -> Kind:
    if kw.get("lying") is False:
        kw.setdefault("flat_base", STANDING_BASE)
    return Kind(name, shape, length, width, tuple(Stage(s, (lo, hi), rgb, spots) for s, lo, hi, rgb, spots in stages),
                **kw)  # type: ignore[arg-type]


PRODUCE: dict[str, Kind] = {k.name: k for k in [
    _k("banana", "banana", (170, 210), (33, 40), [
        ("unripe", 80, 88, (0.45, 0.62, 0.18), 0.0),
        ("ripe", 62, 74, (0.93, 0.80, 0.22), 0.05),
        ("overripe", 42, 56, (0.78, 0.60, 0.20), 0.35)]),
    _k("apple", "revolve", (70, 82), (72, 86), [
        ("firm", 86, 93, (0.75, 0.12, 0.10), 0.02),
        ("ripe", 78, 84, (0.80, 0.20, 0.12), 0.03),
        ("mealy", 66, 75, (0.65, 0.25, 0.12), 0.08)], profile="apple", lying=False),
    _k("pear", "revolve", (90, 115), (60, 72), [
        ("unripe", 82, 90, (0.55, 0.68, 0.22), 0.02),
        ("ripe", 58, 70, (0.80, 0.75, 0.30), 0.06)], profile="pear", lying=False, flat_base=0.06),
    _k("peach", "revolve", (62, 75), (65, 78), [
        ("unripe", 76, 86, (0.85, 0.60, 0.30), 0.0),
        ("ripe", 46, 60, (0.90, 0.45, 0.30), 0.02)], profile="ellipsoid", lying=False),
    _k("lemon", "revolve", (70, 85), (52, 60), [
        ("unripe", 82, 90, (0.60, 0.72, 0.20), 0.0),
        ("ripe", 66, 78, (0.95, 0.85, 0.20), 0.01)], profile="lemon"),
    _k("lime", "revolve", (52, 62), (45, 55), [
        ("unripe", 82, 90, (0.20, 0.50, 0.12), 0.0),
        ("ripe", 66, 78, (0.35, 0.65, 0.18), 0.01)], profile="lemon"),
    _k("orange", "revolve", (70, 82), (72, 84), [
        ("fresh", 74, 84, (0.95, 0.55, 0.10), 0.01),
        ("overripe", 56, 68, (0.85, 0.50, 0.12), 0.06)], profile="ellipsoid", lying=False),
    _k("mango", "revolve", (110, 140), (70, 85), [
        ("unripe", 76, 86, (0.40, 0.60, 0.20), 0.0),
        ("ripe", 50, 64, (0.90, 0.60, 0.20), 0.03)], profile="mango"),
    _k("tomato", "revolve", (50, 62), (58, 72), [
        ("unripe", 70, 82, (0.55, 0.70, 0.25), 0.0),
        ("ripe", 44, 58, (0.85, 0.15, 0.10), 0.0)], profile="oblate", lying=False),
    _k("potato", "revolve", (75, 105), (50, 65), [
        ("fresh", 88, 95, (0.72, 0.58, 0.38), 0.25),
        ("old", 78, 86, (0.62, 0.50, 0.35), 0.40)], profile="ellipsoid", density=1080),
    _k("avocado", "revolve", (95, 115), (62, 72), [
        ("unripe", 82, 90, (0.20, 0.40, 0.12), 0.10),
        ("ripe", 58, 70, (0.15, 0.22, 0.08), 0.20),
        ("overripe", 36, 50, (0.10, 0.12, 0.06), 0.30)], profile="pear"),
    _k("pepper", "revolve", (80, 100), (70, 85), [
        ("fresh", 74, 84, (0.80, 0.10, 0.08), 0.0),
        ("old", 56, 68, (0.65, 0.12, 0.08), 0.05)], profile="pepper", lobes=4, lying=False, density=500),
    _k("carrot", "revolve", (150, 200), (25, 35), [
        ("fresh", 88, 95, (0.95, 0.45, 0.10), 0.05),
        ("old", 76, 85, (0.85, 0.42, 0.12), 0.10)], profile="carrot", density=1030),
    _k("corn", "revolve", (170, 210), (45, 55), [
        ("fresh", 74, 84, (0.95, 0.85, 0.35), 0.15),
        ("old", 85, 92, (0.85, 0.75, 0.40), 0.20)], profile="cob"),
    _k("zucchini", "revolve", (180, 230), (38, 50), [
        ("fresh", 82, 90, (0.15, 0.40, 0.12), 0.10),
        ("old", 66, 76, (0.20, 0.38, 0.14), 0.15)], profile="cob"),
    _k("kiwi", "revolve", (60, 75), (48, 56), [
        ("unripe", 76, 86, (0.50, 0.38, 0.20), 0.30),
        ("ripe", 46, 60, (0.48, 0.36, 0.20), 0.30)], profile="ellipsoid"),
    _k("strawberry", "revolve", (32, 45), (28, 38), [  # lying: stood on its tip it tips over under a press
        ("fresh", 40, 55, (0.85, 0.10, 0.12), 0.25),
        ("overripe", 25, 37, (0.60, 0.06, 0.08), 0.30)], profile="strawberry"),
    _k("garlic", "revolve", (40, 50), (45, 60), [
        ("fresh", 85, 93, (0.93, 0.90, 0.85), 0.05),
        ("old", 75, 84, (0.88, 0.84, 0.75), 0.10)], profile="garlic", lying=False),
]}

# Reference objects: hardness given exactly, TactEx-like rubber calibration shapes.
REFERENCE_SHAPES: dict[str, Shape] = {"cube": "box", "sphere": "revolve", "cylinder": "cylinder"}
REFERENCE_SIZE_MM: tuple[float, float] = (20.0, 40.0)
REFERENCE_RGB = (0.25, 0.25, 0.28)

ALL_KINDS: tuple[str, ...] = (*PRODUCE, *REFERENCE_SHAPES)


def kind(name: str) -> Kind:
    if name not in PRODUCE:
        raise CatalogueError(f"unknown produce kind {name!r}; known: {sorted(PRODUCE)}")
    return PRODUCE[name]


def markdown_table() -> str:
    """The catalogue as a markdown table (sim_rig/README.md shows it; `tactex rig catalogue` prints it)."""
    rows = ["| kind | shape | length × width (mm) | stages: Shore 00 |", "|---|---|---|---|"]
    for k in PRODUCE.values():
        stages = "; ".join(f"{s.name} {s.shore00[0]:g}–{s.shore00[1]:g}" for s in k.stages)
        shape = "curved ridged tube" if k.shape == "banana" else k.profile + (f", {k.lobes} lobes" if k.lobes else "")
        pose = "" if k.lying else ", standing" + (" on a flat base" if k.flat_base else "")
        size = f"{k.length_mm[0]:g}–{k.length_mm[1]:g} × {k.width_mm[0]:g}–{k.width_mm[1]:g}"
        rows.append(f"| {k.name} | {shape}{pose} | {size} | {stages} |")
    return "\n".join(rows)

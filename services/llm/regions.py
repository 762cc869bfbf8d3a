"""Where an object is, in words, from its base-frame position (TactEx answer rules, seed appendix C rule 1).

x (forward) < −170 mm: back, −170…−20: centre, > −20: front; y (left/right) < −520 mm: left,
−520…−400: centre, > −400: right. The rig's workspace (`sim_rig/scene.py`) is laid out to match.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from schemas.base import Vector3

Row = Literal["back", "centre", "front"]
Column = Literal["left", "centre", "right"]

BACK_BELOW_MM, FRONT_ABOVE_MM = -170.0, -20.0
LEFT_BELOW_MM, RIGHT_ABOVE_MM = -520.0, -400.0


@dataclass(frozen=True)
class Region:
    row: Row
    column: Column

    @property
    def name(self) -> str:
        """"front left", "back centre", "centre right", or "centre" when both are centre."""
        return "centre" if self.row == self.column == "centre" else f"{self.row} {self.column}"

    @property
    def phrase(self) -> str:
        """As an answer says it: "at the front left", "in the centre"."""
        return "in the centre" if self.name == "centre" else f"at the {self.name}"


def row_of(x_mm: float) -> Row:
    return "back" if x_mm < BACK_BELOW_MM else "front" if x_mm > FRONT_ABOVE_MM else "centre"


def column_of(y_mm: float) -> Column:
    return "left" if y_mm < LEFT_BELOW_MM else "right" if y_mm > RIGHT_ABOVE_MM else "centre"


def region_of(position_m: Vector3) -> Region:
    """The region of a base-frame position in metres (the wire unit). Rounded to µm, so that a value on a
    threshold (-0.17 m) is not pushed across it by binary floating point."""
    return Region(row_of(round(position_m.x * 1000, 3)), column_of(round(position_m.y * 1000, 3)))

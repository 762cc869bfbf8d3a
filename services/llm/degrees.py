"""Which end of the Shore 00 scale a superlative asks for, and the words that name it.

Ripening softens fruit (the catalogue's stages fall in Shore 00 as a kind ripens), so "ripest" is
the lowest Shore 00 of a kind and "least ripe" the highest; "softest" is the lowest, "hardest" the
highest. Values closer than `CLOSE_SHORE00` are reported as about equal (seed rule 2: do not
over-interpret small differences).
"""

from __future__ import annotations

from typing import Literal

from schemas.analysis import Property

End = Literal["most", "least"]
CLOSE_SHORE00 = 2.0

_HIGHER_IS_MORE: dict[Property, bool] = {"hardness": True, "softness": False, "ripeness": False}

# (comparative, superlative, plain adjective) for each property and end
WORDS: dict[tuple[Property, End], tuple[str, str]] = {
    ("hardness", "most"): ("harder", "hardest"), ("hardness", "least"): ("less hard", "least hard"),
    ("softness", "most"): ("softer", "softest"), ("softness", "least"): ("less soft", "least soft"),
    ("ripeness", "most"): ("riper", "ripest"), ("ripeness", "least"): ("less ripe", "least ripe"),
}
ADJECTIVE: dict[Property, str] = {"hardness": "hard", "softness": "soft", "ripeness": "ripe"}


def score(prop: Property, end: End, shore00: float) -> float:
    """Larger means more of what was asked for: the object with the largest score is the answer."""
    higher = _HIGHER_IS_MORE[prop] == (end == "most")
    return shore00 if higher else -shore00

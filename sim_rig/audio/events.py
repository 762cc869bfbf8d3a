"""What the rig tells the synthesiser: contact events and the geometry of a cup being filled."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from sim_rig.audio.materials import Material

SPEED_OF_SOUND = 343.0  # m/s, air at 20 °C
END_CORRECTION = 0.62  # open end of an unflanged pipe radiates as if ~0.6 radii longer

EventKind = Literal["impact", "scrape", "bead"]


@dataclass(frozen=True)
class AirColumn:
    """A cup as an air column closed by the pile at the bottom and open at the rim.

    Its quarter-wave resonance f₀ = c / (4 (L_air + 0.62 a)) rises as the fill shortens L_air, and
    the pile damps the wall: the wall's loss factor grows by `pile_loss` × fill / height and beads
    landing on the pile pass less of their impulse to the wall.
    """

    height_m: float = 0.10
    radius_m: float = 0.03
    fill_m: float = 0.0  # height of the pile (or liquid) in the cup
    q: float = 10.0  # quality factor of the air resonance (radiation + wall losses)
    air_gain: float = 0.08  # peak response of the air resonance, full scale per N of bead force
    pile_loss: float = 0.08  # extra wall loss factor with the cup full
    pile_absorption: float = 0.5  # fraction of a bead's impulse a full pile swallows before the wall
    pile_restitution: float = 0.2  # beads landing on beads: a granular pile is nearly inelastic

    @property
    def air_length_m(self) -> float:
        return max(self.height_m - self.fill_m, 0.0)

    @property
    def fill_fraction(self) -> float:
        return min(max(self.fill_m / self.height_m, 0.0), 1.0)

    def resonance_hz(self) -> float:
        """Quarter-wave air-column resonance of the empty part of the cup."""
        return air_column_hz(self.air_length_m, self.radius_m)


def air_column_hz(air_length_m: float, radius_m: float, speed_of_sound: float = SPEED_OF_SOUND) -> float:
    """f₀ = c / (4 (L_air + 0.62 a)): a tube closed at one end, open (end-corrected) at the other."""
    return speed_of_sound / (4.0 * (max(air_length_m, 0.0) + END_CORRECTION * radius_m))


@dataclass(frozen=True)
class ContactEvent:
    """One contact for one microphone.

    `material` is the body the microphone hears ringing (the base, the cup, the held object);
    `partner` is the other body (None: the same material) and, with `material`, sets the Hertz
    contact time. Impacts use the normal speed and the moving body's mass; scrapes last `duration_s`
    (one control step) and use the normal force and slip speed; a bead event is `duration_s` of
    pouring at `rate_hz` beads per second of `mass_kg` each, falling at `normal_speed_mps` into the cup
    described by `air`.
    """

    time_s: float
    kind: EventKind
    material: str | Material
    normal_force_n: float = 0.0
    normal_speed_mps: float = 0.0
    slip_speed_mps: float = 0.0
    mass_kg: float = 0.05
    radius_m: float = 0.02  # local radius of curvature at the contact (Hertz)
    size_m: float | None = None  # size of the ringing body; None: the material's reference size
    partner: str | Material | None = None
    duration_s: float = 0.0
    rate_hz: float = 0.0
    air: AirColumn | None = None
    track: str | None = None  # scrapes with one track id continue one sliding path across steps
    gain: float = 1.0  # coupling from this contact to the microphone (distance, mounting)

    def __post_init__(self) -> None:
        if self.kind not in ("impact", "scrape", "bead"):
            raise ValueError(f"unknown contact event kind {self.kind!r}")
        if self.kind in ("scrape", "bead") and self.duration_s <= 0:
            raise ValueError(f"a {self.kind} event needs duration_s > 0")
        if self.mass_kg <= 0 or self.radius_m <= 0 or (self.size_m is not None and self.size_m <= 0):
            raise ValueError("mass_kg, radius_m and size_m must be positive")
        if self.kind == "bead" and self.air is None:
            raise ValueError("a bead event needs the cup geometry (air=AirColumn(...))")

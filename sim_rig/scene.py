"""Scene files and the seeded scene generator.

A scene is a table, a camera and objects in the arm's base frame (metres, x forward, z up, the table
top at z = 0). Objects say their kind and either a ripeness stage (Shore 00 drawn inside the stage's
band) or an explicit Shore 00; `resolve()` fills every unspecified value from the scene's seed, so a
resolved scene is complete ground truth. Scenes load from and save to YAML or JSON.

The default workspace matches the TactEx rig: objects beside the arm at x ∈ [−0.30, 0.10] m,
y ∈ [−0.65, −0.30] m, so the answer rules' regions (x < −170 mm back, y < −520 mm left, …) apply.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Literal

import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict, Field, model_validator

from sim_rig.objects.catalogue import PRODUCE, REFERENCE_SHAPES, REFERENCE_SIZE_MM, kind


def _within(band: tuple[float, float], u: float) -> float:
    """The value a fraction `u` of the way through `band`, rounded to 0.1."""
    return round(float(band[0] + u * (band[1] - band[0])), 1)


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Workspace(_Model):
    x: tuple[float, float] = (-0.30, 0.10)
    y: tuple[float, float] = (-0.65, -0.30)
    min_reach_m: float = 0.25
    max_reach_m: float = 0.78  # the 850 mm arm, less the probe's hover height and the pad

    def contains(self, x: float, y: float) -> bool:
        reach = math.hypot(x, y)
        return (self.x[0] <= x <= self.x[1] and self.y[0] <= y <= self.y[1]
                and self.min_reach_m <= reach <= self.max_reach_m)


class CameraSpec(_Model):
    """A fixed eye-to-hand RGB-D camera looking from `position` at `target`, RealSense D435-like."""

    resolution: Literal["640x480", "1280x720"] = "640x480"
    position: tuple[float, float, float] = (-0.10, -0.12, 0.62)
    target: tuple[float, float, float] = (-0.10, -0.475, 0.0)
    depth_noise_at_1m_m: float = Field(0.004, ge=0, description="σ_z = this · z² (≈1 mm at 0.5 m)")

    @property
    def size(self) -> tuple[int, int]:
        w, h = self.resolution.split("x")
        return int(w), int(h)


class ScaleSpec(_Model):
    """A kitchen scale on the table: a platform whose load is measured (grams, 0.1 g steps)."""

    x: float = 0.2
    y: float = -0.45
    half_size_m: float = Field(0.07, gt=0)
    resolution_g: float = Field(0.1, gt=0)
    noise_g: float = Field(0.05, ge=0)


class SceneObject(_Model):
    name: str = ""
    kind: str
    ripeness: str | None = None
    shore00: float | None = Field(None, ge=0, le=100)
    length_mm: float | None = Field(None, gt=0)
    width_mm: float | None = Field(None, gt=0)
    x: float
    y: float
    yaw_deg: float = 0.0
    colour_seed: int | None = None

    @model_validator(mode="after")
    def _check(self) -> SceneObject:
        if self.kind in REFERENCE_SHAPES:
            if self.shore00 is None:
                raise ValueError(f"a reference {self.kind} needs an explicit shore00")
            if self.ripeness is not None:
                raise ValueError("reference objects have no ripeness")
        else:
            stage = kind(self.kind).stage(self.ripeness)  # raises on unknown kind or stage
            if self.shore00 is not None and not stage.shore00[0] <= self.shore00 <= stage.shore00[1]:
                raise ValueError(f"{self.kind} {stage.name} spans Shore 00 {stage.shore00}, not {self.shore00}")
        return self

    @property
    def is_reference(self) -> bool:
        return self.kind in REFERENCE_SHAPES

    def footprint_radius_m(self) -> float:
        """Radius of a circle on the table that holds the object, for spacing objects apart."""
        length, width = (self.length_mm or 0) / 1000, (self.width_mm or 0) / 1000
        if self.is_reference:
            return length * 0.75
        return max(length, width) / 2 if kind(self.kind).lying else width / 2


class Scene(_Model):
    name: str = "scene"
    seed: int = 0
    workspace: Workspace = Field(default_factory=Workspace)
    camera: CameraSpec = Field(default_factory=CameraSpec)
    scale: ScaleSpec | None = None
    arm: Literal["ufactory_850", "franka_panda"] | None = Field(
        "ufactory_850", description="mounted at the base-frame origin on the table; None: no arm")
    arm_tool: Literal["gelsight", "charuco"] = Field(
        "gelsight", description="what the uFactory carries: the GelSight, or the calibration board")
    gelsight_setup: Literal["A", "B"] = Field(
        "B", description="the GelSight build (sim_rig.tactile.config.SETUPS): B, the sensor the shipped hardness"
                         " model is fine-tuned for; A, the pretraining datasets' sensor")
    contact_mic: bool = Field(
        True, description="a contact microphone on the GelSight's pad (sim_rig.devices.AudioDevice); TactEx's "
                          "own rig has none (and its synthesis was 11 % of the rig's samples in the scenarios)")
    objects: list[SceneObject] = Field(default_factory=list)

    def resolve(self) -> Scene:
        """Fill names, sizes, Shore 00 and colour seeds from the seed. Idempotent."""
        rng = np.random.default_rng(self.seed)
        counts: dict[str, int] = {}
        resolved = []
        for obj in self.objects:
            draws = rng.random(4)  # always four draws per object, so one object's choices never shift another's
            updates: dict[str, object] = {}
            if not obj.name:
                updates["name"] = f"{obj.kind}_{counts.get(obj.kind, 0)}"
            counts[obj.kind] = counts.get(obj.kind, 0) + 1
            if obj.is_reference:
                size = obj.length_mm or _within(REFERENCE_SIZE_MM, draws[0])
                updates.update(length_mm=size, width_mm=obj.width_mm or size)
            else:
                k = kind(obj.kind)
                stage = k.stage(obj.ripeness)
                updates["ripeness"] = stage.name
                if obj.shore00 is None:
                    updates["shore00"] = _within(stage.shore00, draws[1])
                if obj.length_mm is None:
                    updates["length_mm"] = _within(k.length_mm, draws[2])
                if obj.width_mm is None:
                    updates["width_mm"] = _within(k.width_mm, draws[0])
            if obj.colour_seed is None:
                updates["colour_seed"] = int(draws[3] * 2**31)
            resolved.append(obj.model_copy(update=updates))
        names = [o.name for o in resolved]
        if len(set(names)) != len(names):
            raise ValueError(f"object names must be unique: {names}")
        return self.model_copy(update={"objects": resolved})

    # --- files -----------------------------------------------------------------------------------
    @classmethod
    def load(cls, path: Path | str) -> Scene:
        path = Path(path)
        text = path.read_text()
        data = json.loads(text) if path.suffix == ".json" else yaml.safe_load(text)
        return cls.model_validate(data)

    def save(self, path: Path | str) -> None:
        path = Path(path)
        data = self.model_dump(mode="json", exclude_defaults=False)
        path.write_text(json.dumps(data, indent=2) if path.suffix == ".json"
                       else yaml.safe_dump(data, sort_keys=False, default_flow_style=None))


def generate(seed: int, n_objects: int, kinds: list[str] | None = None, workspace: Workspace | None = None,
             reference_fraction: float = 0.0, max_tries: int = 2000) -> Scene:
    """N non-overlapping, reachable objects drawn from `kinds` (default: every produce kind)."""
    rng = np.random.default_rng(seed)
    workspace = workspace or Workspace()
    pool = kinds or sorted(PRODUCE)
    placed: list[SceneObject] = []
    tries = 0
    while len(placed) < n_objects:
        tries += 1
        if tries > max_tries:
            raise ValueError(f"could not place {n_objects} objects without overlap (placed {len(placed)})")
        if rng.random() < reference_fraction:
            name = str(rng.choice(sorted(REFERENCE_SHAPES)))
            candidate = SceneObject(kind=name, shore00=round(float(rng.uniform(20, 95)), 1), x=0, y=0)
        else:
            name = str(rng.choice(pool))
            stage = str(rng.choice([s.name for s in kind(name).stages]))
            candidate = SceneObject(kind=name, ripeness=stage, x=0, y=0)
        x, y = rng.uniform(*workspace.x), rng.uniform(*workspace.y)
        candidate = candidate.model_copy(update={"x": round(float(x), 4), "y": round(float(y), 4),
                                                 "yaw_deg": round(float(rng.uniform(0, 180)), 1)})
        probe = Scene(seed=seed + len(placed) + 1, objects=[*placed, candidate]).resolve().objects[-1]
        if not workspace.contains(probe.x, probe.y):
            continue
        margin = 0.015
        if all(math.hypot(probe.x - o.x, probe.y - o.y) > probe.footprint_radius_m() + o.footprint_radius_m()
               + margin for o in placed):
            placed.append(probe)
    return Scene(name=f"generated-{seed}-{n_objects}", seed=seed, workspace=workspace, objects=placed).resolve()

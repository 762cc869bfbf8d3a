"""The dataset generators: each plans presses from (seed, index) alone and renders one press.

Planning draws every parameter of press i from its own generator seeded by (dataset seed, name, i),
so a press does not depend on how many presses there are, on their order or on the worker count, and
a run with a smaller `--n` yields a prefix of the full dataset. Grouped datasets (objects, fruit
stages) go round-robin over their groups, so any prefix covers the groups evenly.
"""

from __future__ import annotations

import zlib
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from services.tactile.datasets.collect import SEARCH_STEP_MM, Rule, collect
from sim_rig.tactile.config import SETUPS, GelSightConfig, default_config, setup_b
from sim_rig.tactile.gelsight import GelSightSim
from sim_rig.tactile.shapes import Box, Cylinder, Ellipsoid, Shape, Sphere

if TYPE_CHECKING:
    from sim_rig.scene import SceneObject

GENERATOR_VERSION = "1.7.0"  # 1.1: arm presses aim above the centre of mass (sim_rig.press.top_of);
# 1.2: the gel pad contact yields (~1 N/mm pairs, sim_rig.world.pad_timeconst), so arm presses deepen as commanded;
# 1.3: hardness-arm; top_of casts five rays (one through a revolved mesh's pole vertex could miss it);
# 1.4: pears stand on a flattened base and strawberries lie on their side (both tipped over under a press)
# 1.5: arm presses run as the arm service's probe does: the search also stops at 2 N wrist force, and a step
#      is over once the joints rest, not after the controller's 1.5 s settle timeout (pressed that long,
#      lying strawberries rolled 10-25 mm out from under the pad); standing round kinds rest on a flat base
#      (sim_rig.objects.catalogue.STANDING_BASE), not on their pole vertex
# 1.6: hardness-arm(-fruit) presses aim where the product does, at the highest band (sim_rig.press.highest_band_of;
#      4-28 mm off top_of on banana, avocado, mango, carrot), off it by the camera's error (ARM_AIM_SD_MM per axis)
# 1.7: hardness-arm's reference shapes span Shore 00 20-95, not 20-80 (produce reaches 95; the model fine-tuned
#      on 1.6.0 read cubes and cylinders at 95 as 73-77, benchmarks.hardness_sweep); every other field is 1.6.0's
Split = Literal["train", "val", "test"]


@dataclass(frozen=True)
class PressSpec:
    """One planned press: everything needed to render it, and its row of index.csv."""

    id: str
    index: int
    seed: int
    kind: str  # object kind: shape family, named fine-tuning object or produce kind
    shape: str  # analytic shape type (sphere, cylinder, box, ellipsoid) or "mujoco" for arm presses
    params: dict[str, Any]
    shore00: float
    x_mm: float  # press point off the object's centre (analytic: pad frame, x right, y down; arm: table x, y)
    y_mm: float
    yaw_deg: float
    split: Split
    group: str = ""  # fine-tuning object or fruit kind/stage; "" for pretraining
    ripeness: str | None = None

    @property
    def file(self) -> str:
        return f"presses/{self.id}.npz"


@dataclass(frozen=True)
class Rendered:
    reference: np.ndarray
    frames: list[np.ndarray]
    extra: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class Generator:
    name: str
    description: str
    default_n: int
    setup: Literal["A", "B"]
    source: Literal["analytic", "arm"]
    plan_one: Callable[[int, np.random.Generator], dict[str, Any]]
    render: Callable[[PressSpec], Rendered]

    def config(self) -> GelSightConfig:
        return SETUPS[self.setup]()

    def plan(self, index: int, seed: int) -> PressSpec:
        press_seed = press_seed_of(seed, self.name, index)
        fields = self.plan_one(index, np.random.default_rng(press_seed))
        return PressSpec(id=f"{index:06d}", index=index, seed=press_seed, **fields)


def press_seed_of(seed: int, name: str, index: int) -> int:
    """A 31-bit seed from the dataset seed, the generator name and the press index."""
    state = np.random.SeedSequence([seed, zlib.crc32(name.encode()), index]).generate_state(1)[0]
    return int(state) & 0x7FFFFFFF


def _split(rng: np.random.Generator) -> Split:
    u = rng.random()
    return "train" if u < 0.8 else "val" if u < 0.9 else "test"


def _r(value: float, digits: int = 3) -> float:
    return round(float(value), digits)


# -- analytic shapes --------------------------------------------------------------------------------
def build_shape(spec: PressSpec) -> Shape:
    p, centre = spec.params, (spec.x_mm, spec.y_mm)
    if spec.shape == "sphere":
        return Sphere(p["radius_mm"], centre)
    if spec.shape == "cylinder":
        return Cylinder(p["radius_mm"], centre, spec.yaw_deg, p.get("length_mm", np.inf))
    if spec.shape == "box":
        return Box((p["size_x_mm"], p["size_y_mm"]), (centre[0] + p.get("shift_x_mm", 0.0), centre[1]),
                   spec.yaw_deg)
    if spec.shape == "ellipsoid":
        return Ellipsoid((p["a_mm"], p["b_mm"], p["c_mm"]), centre, spec.yaw_deg)
    raise ValueError(f"unknown analytic shape {spec.shape!r}")


def _render_analytic(config: Callable[[], GelSightConfig], rule: Rule) -> Callable[[PressSpec], Rendered]:
    def render(spec: PressSpec) -> Rendered:
        sim = GelSightSim(config(), seed=spec.seed)
        got = collect(sim, build_shape(spec), spec.shore00, spec.params["start_gap_mm"], rule)
        return Rendered(got.reference, got.frames, {"depths_mm": got.depths_mm, "ssim": got.ssim,
                                                    "contact_fired": got.contact_fired, "contact_rule": rule})
    return render


def _seen_shape(rng: np.random.Generator) -> tuple[str, str, dict[str, float]]:
    """Pretraining shapes: spheres, cylinders, cubes/boxes smaller than the pad, near-round ellipsoids.

    Sizes stay small enough that the imprint has edges inside the pad: a face wider than the pad pushes
    the gel in evenly and SSIM never falls to 0.90 (see `contact_fired`)."""
    family = str(rng.choice(["sphere", "cylinder", "cube", "box", "ellipsoid"]))
    if family == "sphere":
        return family, "sphere", {"radius_mm": _r(rng.uniform(3.0, 15.0))}
    if family == "cylinder":
        return family, "cylinder", {"radius_mm": _r(rng.uniform(2.0, 8.0))}
    if family in ("cube", "box"):
        side = rng.uniform(4.0, 10.0)
        other = side if family == "cube" else side * rng.uniform(1.1, 1.6)
        return family, "box", {"size_x_mm": _r(side), "size_y_mm": _r(other)}
    a = rng.uniform(4.0, 14.0)
    return family, "ellipsoid", {"a_mm": _r(a), "b_mm": _r(a * rng.uniform(0.7, 1.0)),
                                 "c_mm": _r(rng.uniform(4.0, 14.0))}


def _unseen_shape(rng: np.random.Generator) -> tuple[str, str, dict[str, float]]:
    """Kept out of pretraining: a large box's straight edge across the pad, elongated ellipsoids
    (a/b 2.5–4, pretraining stops at 1.43) and short cylinders whose flat ends show."""
    family = str(rng.choice(["box_edge", "elongated_ellipsoid", "short_cylinder"]))
    if family == "box_edge":
        # a 30 mm face whose edge sits within ±3 mm of the pad centre
        return family, "box", {"size_x_mm": 30.0, "size_y_mm": 30.0,
                               "shift_x_mm": _r(float(rng.choice([-15.0, 15.0])) + rng.uniform(-3.0, 3.0))}
    if family == "elongated_ellipsoid":
        b = rng.uniform(4.0, 8.0)
        return family, "ellipsoid", {"a_mm": _r(b * rng.uniform(2.5, 4.0)), "b_mm": _r(b),
                                     "c_mm": _r(rng.uniform(5.0, 15.0))}
    return family, "cylinder", {"radius_mm": _r(rng.uniform(4.0, 12.0)), "length_mm": _r(rng.uniform(4.0, 10.0))}


def _shape_press(pick: Callable[[np.random.Generator], tuple[str, str, dict[str, float]]],
                 all_test: bool) -> Callable[[int, np.random.Generator], dict[str, Any]]:
    def plan_one(index: int, rng: np.random.Generator) -> dict[str, Any]:
        family, shape, params = pick(rng)
        params["start_gap_mm"] = _r(rng.uniform(0.0, SEARCH_STEP_MM))  # breaks the search-step staircase
        shore = _r(rng.uniform(20.0, 95.0), 1)
        x, y = (_r(v) for v in rng.uniform(-2.0, 2.0, 2))
        yaw = _r(rng.uniform(0.0, 180.0), 1)
        split: Split = "test" if all_test else _split(rng)
        return {"kind": family, "shape": shape, "params": params, "shore00": shore, "x_mm": x, "y_mm": y,
                "yaw_deg": yaw, "split": split}
    return plan_one


# -- fine-tuning objects (setup B) ------------------------------------------------------------------
# TactEx's seven: five rubber cubes, an elastic band, a glasses pouch (Shore 00).
FINETUNE_OBJECTS: tuple[tuple[str, str, dict[str, float], float], ...] = (
    ("cube_66", "box", {"size_x_mm": 20.0, "size_y_mm": 20.0}, 66.0),
    ("cube_70", "box", {"size_x_mm": 20.0, "size_y_mm": 20.0}, 70.0),
    ("cube_74", "box", {"size_x_mm": 20.0, "size_y_mm": 20.0}, 74.0),
    ("cube_77", "box", {"size_x_mm": 20.0, "size_y_mm": 20.0}, 77.0),
    ("cube_80", "box", {"size_x_mm": 20.0, "size_y_mm": 20.0}, 80.0),
    ("elastic_band", "cylinder", {"radius_mm": 3.0}, 88.0),  # a rubber cord lying across the pad
    ("glasses_pouch", "ellipsoid", {"a_mm": 35.0, "b_mm": 20.0, "c_mm": 6.0}, 62.0),  # a flat padded case
)
FINETUNE_POSES = 40


def _finetune_plan(index: int, rng: np.random.Generator) -> dict[str, Any]:
    name, shape, params, shore = FINETUNE_OBJECTS[index % len(FINETUNE_OBJECTS)]
    x, y = (_r(v) for v in rng.uniform(-5.0, 5.0, 2))
    return {"kind": name, "shape": shape,
            "params": {**params, "start_gap_mm": _r(rng.uniform(0.0, SEARCH_STEP_MM)),
                       "pose": index // len(FINETUNE_OBJECTS)},
            "shore00": shore, "x_mm": x, "y_mm": y, "yaw_deg": _r(rng.uniform(0.0, 45.0), 1), "split": _split(rng),
            "group": name}


# -- fruit through the arm --------------------------------------------------------------------------
FRUIT_GROUPS: tuple[tuple[str, str], ...] = (
    ("mango", "unripe"), ("mango", "ripe"), ("lime", "unripe"), ("lime", "ripe"), ("tomato", "unripe"),
    ("tomato", "ripe"), ("banana", "unripe"), ("banana", "ripe"), ("banana", "overripe"),
    ("avocado", "unripe"), ("avocado", "ripe"), ("avocado", "overripe"),
)
FRUIT_PRESSES = 20


def _arm_scene_object(spec_params: dict[str, Any], kind: str, ripeness: str | None) -> SceneObject:
    from sim_rig.scene import SceneObject

    return SceneObject(kind=kind, ripeness=ripeness, shore00=spec_params["shore00"],
                       length_mm=spec_params["length_mm"], width_mm=spec_params["width_mm"],
                       x=spec_params["table_x_m"], y=spec_params["table_y_m"], yaw_deg=spec_params["table_yaw_deg"],
                       colour_seed=spec_params["colour_seed"])


def _arm_plan_fields(obj: SceneObject, rng: np.random.Generator, x: float, y: float, split: Split,
                     group: str) -> dict[str, Any]:
    """Place `obj` (kind, and a stage or a Shore 00) at (x, y) with a random yaw; the plan's fields."""
    from sim_rig.scene import Scene

    yaw = _r(rng.uniform(0.0, 180.0), 1)
    scene_seed = int(rng.integers(2**31))
    # the scene's own seed draws the fruit's size (and Shore 00 inside the stage's band, if not given)
    obj = Scene(seed=scene_seed, objects=[obj.model_copy(update={"x": _r(x, 4), "y": _r(y, 4), "yaw_deg": yaw})]
                ).resolve().objects[0]
    params = {"scene_seed": scene_seed, "shore00": obj.shore00, "length_mm": obj.length_mm,
              "width_mm": obj.width_mm, "table_x_m": obj.x, "table_y_m": obj.y, "table_yaw_deg": yaw,
              "colour_seed": obj.colour_seed}
    return {"kind": obj.kind, "shape": "mujoco", "params": params, "shore00": float(obj.shore00 or 0.0), "x_mm": 0.0,
            "y_mm": 0.0, "yaw_deg": yaw, "split": split, "group": group, "ripeness": obj.ripeness}


def _fruit_plan(index: int, rng: np.random.Generator) -> dict[str, Any]:
    from sim_rig.scene import SceneObject

    kind, ripeness = FRUIT_GROUPS[index % len(FRUIT_GROUPS)]
    x, y = -0.10 + rng.uniform(-0.03, 0.03), -0.45 + rng.uniform(-0.03, 0.03)
    return _arm_plan_fields(SceneObject(kind=kind, ripeness=ripeness, x=0, y=0), rng, x, y, "test",
                            f"{kind}/{ripeness}")


# -- rig objects anywhere in the workspace through the arm: fine-tuning for the rig's own presses ------
# hardness-arm: every kind the rig places except fruit-ripeness's five, so a model fine-tuned on it alone
# meets those kinds first in fruit-ripeness; hardness-arm-fruit: those five, at new places and seeds.
# Produce draws a stage, then a Shore 00 in it; the reference shapes span the whole scale the product reads,
# Shore 00 20–95 (produce reaches 95).
ARM_KINDS: tuple[str, ...] = ("cube", "sphere", "cylinder", "apple", "pear", "peach", "lemon", "orange", "potato",
                              "pepper", "carrot", "corn", "zucchini", "kiwi", "strawberry", "garlic")
ARM_FRUIT_KINDS: tuple[str, ...] = tuple(dict.fromkeys(kind for kind, _ in FRUIT_GROUPS))
ARM_PRESSES = 25
ARM_SHAPE_SHORE00 = (20.0, 95.0)  # 1.6.0 drew 20–80 and left the stiff end to produce alone
# The product presses at segmentation.centroid.top, 2.4 mm from the noise-free highest band on average (bias
# (0.8, 2.1) mm, sd 1.1 / 0.9 per base axis; python -m benchmarks.press_aim): an isotropic 2 mm covers it and
# a lab's other camera.
ARM_AIM_SD_MM = 2.0
ARM_AIM_MAX_MM = 5.0


def _arm_objects(kinds: tuple[str, ...]) -> Callable[[int, np.random.Generator], dict[str, Any]]:
    def plan_one(index: int, rng: np.random.Generator) -> dict[str, Any]:
        from sim_rig.objects.catalogue import REFERENCE_SHAPES, kind
        from sim_rig.scene import SceneObject, Workspace

        name = kinds[index % len(kinds)]
        if name in REFERENCE_SHAPES:
            obj = SceneObject(kind=name, shore00=_r(rng.uniform(*ARM_SHAPE_SHORE00), 1), x=0, y=0)
        else:
            obj = SceneObject(kind=name, ripeness=str(rng.choice([s.name for s in kind(name).stages])), x=0, y=0)
        workspace = Workspace()
        while True:  # anywhere the arm probes in a scenario, so presses see the arm's whole range of postures
            x, y = rng.uniform(*workspace.x), rng.uniform(*workspace.y)
            if workspace.contains(x, y):
                break
        fields = _arm_plan_fields(obj, rng, x, y, _split(rng), name)
        # drawn last, so every other field is 1.5.0's
        aim = np.clip(rng.normal(0.0, ARM_AIM_SD_MM, 2), -ARM_AIM_MAX_MM, ARM_AIM_MAX_MM)
        return {**fields, "params": {**fields["params"], "aim": "highest_band"}, "x_mm": _r(aim[0], 2),
                "y_mm": _r(aim[1], 2)}
    return plan_one


def _arm_render(spec: PressSpec) -> Rendered:
    from services.tactile.metrics import ssim_volume
    from sim_rig.press import highest_band_of, press
    from sim_rig.scene import Scene
    from sim_rig.world import World

    obj = _arm_scene_object(spec.params, spec.kind, spec.ripeness)
    # pressed with the fine-tuning sensor (setup B), as TactEx pressed fruit with its own sensor
    world = World(Scene(name=f"press-{spec.id}", seed=spec.params["scene_seed"], objects=[obj], gelsight_setup="B"))
    try:
        world.settle(0.3)
        name = world.scene.objects[0].name
        at = (highest_band_of(world, name) + [spec.x_mm / 1000, spec.y_mm / 1000, 0.0]
              if spec.params.get("aim") == "highest_band" else None)  # None: top_of (fruit-ripeness, up to 1.5)
        got = press(world, name, at=at)
    finally:
        world.close()
    ssim = [ssim_volume(got.reference, f) for f in got.frames]
    # press() takes its frames at its search limit when nothing found contact (a fruit slipped from under
    # the pad): say so. Contact by the wrist force counts, as it does for the arm service's probe.
    return Rendered(got.reference, got.frames, {
        "depths_mm": [_r(d, 4) for d in got.depths_mm], "ssim": ssim, "contact_fired": got.contact is not None,
        "contact_by": got.contact, "contact_rule": "tactex+force", "sim_s": _r(got.sim_s)})


GENERATORS: dict[str, Generator] = {g.name: g for g in (
    Generator("hardness-pretrain", "regular shapes (spheres, cylinders, cubes/boxes, ellipsoids) across Shore 00"
              " 20–95, setup A, analytic gap maps, contact at SSIM ≤ 0.90", 5000, "A", "analytic",
              _shape_press(_seen_shape, all_test=False), _render_analytic(default_config, "ssim90")),
    Generator("hardness-finetune", "TactEx's 7 objects (5 rubber cubes 66–80, elastic band 88, glasses pouch 62),"
              " 40 poses each (x, y ± 5 mm, yaw 0–45°), setup B, analytic gap maps offset by the pose,"
              " TactEx's contact rule", len(FINETUNE_OBJECTS) * FINETUNE_POSES, "B", "analytic",
              _finetune_plan, _render_analytic(setup_b, "tactex")),
    Generator("fruit-ripeness", "mango, lime, tomato at two stages, banana and avocado at three, 20 presses"
              " each, through the arm in a MuJoCo world (sim_rig.press.press), setup B",
              len(FRUIT_GROUPS) * FRUIT_PRESSES, "B", "arm", _fruit_plan, _arm_render),
    Generator("hardness-arm", "the rig's other kinds (cube, sphere and cylinder at Shore 00 20–95, 13 produce kinds"
              " at their stages; none of fruit-ripeness's five) anywhere in the workspace, random yaw, 25 presses"
              " each, through the arm (sim_rig.press.press), setup B", len(ARM_KINDS) * ARM_PRESSES, "B", "arm",
              _arm_objects(ARM_KINDS), _arm_render),
    Generator("hardness-arm-fruit", "fruit-ripeness's five kinds (mango, lime, tomato, banana, avocado) at a random"
              " stage anywhere in the workspace, random yaw, 25 presses each, through the arm, setup B",
              len(ARM_FRUIT_KINDS) * ARM_PRESSES, "B", "arm", _arm_objects(ARM_FRUIT_KINDS), _arm_render),
    Generator("hardness-unseen-shapes", "shapes kept out of pretraining (box edges, elongated ellipsoids, short"
              " cylinders) across Shore 00 20–95, setup A, contact at SSIM ≤ 0.90", 600, "A", "analytic",
              _shape_press(_unseen_shape, all_test=True), _render_analytic(default_config, "ssim90")),
)}


def get(name: str) -> Generator:
    if name not in GENERATORS:
        raise KeyError(f"unknown dataset {name!r}; known: {sorted(GENERATORS)}")
    return GENERATORS[name]


def spec_meta(spec: PressSpec, generator: Generator) -> dict[str, Any]:
    return {**asdict(spec), "file": spec.file, "generator": generator.name, "generator_version": GENERATOR_VERSION,
            "setup": generator.setup, "source": generator.source}

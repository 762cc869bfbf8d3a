"""Dense packing (MULSA supplementary §4.1): push a held 40 × 60 mm cylinder peg into a base whose
pocket hides one of four bumps.

The Franka holds the peg between its GelSight-padded fingers, 12 mm below the peg's top. Each episode
starts with the peg 3–9 mm right of (−y) or behind (−x) the pocket centre, its bottom 4–6 mm above the
rim. An action is one of 27 labels (±δ or 0 on x, y, z; δx = δy = 0.3 mm, δz = 1 mm, `services.mulsa.
actions`) applied to the commanded TCP at 10 Hz. Success: the peg's bottom within 1.5 mm of the floor.

The table camera looks at the base from the front, at ≈ 33° elevation, so once the peg is over the
pocket it hides the bump (as on the real rig); the wrist camera looks down past the fingertips.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mink
import mujoco
import numpy as np

from services.mulsa.actions import packing_delta
from sim_rig.tasks.packing.bases import BASE_KINDS, FLOOR_M, HEIGHT_M, BaseGeometry, BaseKind, add_base, draw_geometry
from sim_rig.tasks.rig import (
    SCALE_TOP_M,
    MulsaRig,
    Observation,
    SensorConfig,
    StepResult,
    base_spec,
    tool_down_pose,
)

PEG_RADIUS_M = 0.020
PEG_HALF_HEIGHT_M = 0.030
PEG_MASS_KG = 0.05  # a 3-D-printed PLA cylinder with ~50 % infill
GRIP_BELOW_TOP_M = 0.012  # pad centres below the peg's top
RIGID_SHORE00 = 100.0


@dataclass(frozen=True)
class PackingConfig:
    base_xy: tuple[float, float] = (0.45, -0.20)
    start_offset_m: tuple[float, float] = (0.003, 0.009)  # range of the start offset from the pocket centre
    start_height_m: tuple[float, float] = (0.004, 0.006)  # peg bottom above the rim
    max_steps: int = 200
    success_tol_m: float = 1.5e-3
    sensors: SensorConfig = field(default_factory=SensorConfig)


def default_config() -> PackingConfig:
    return PackingConfig()


class PackingTask:
    """One packing episode on one base. `reset()` once, then `step(label)` until `done`."""

    name = "packing"
    num_actions = 27

    def __init__(self, kind: BaseKind, seed: int = 0, config: PackingConfig | None = None) -> None:
        if kind not in BASE_KINDS:
            raise ValueError(f"unknown base {kind!r}; known: {BASE_KINDS}")
        self.config = cfg = config or default_config()
        self.seed = seed
        rng = np.random.default_rng([seed, BASE_KINDS.index(kind)])
        self.geometry: BaseGeometry = draw_geometry(kind, rng)
        side = "right" if rng.random() < 0.5 else "behind"
        lo, hi = cfg.start_offset_m
        steps = int(round(rng.uniform(lo, hi) / 0.3e-3))  # on the action lattice, so alignment can be exact
        self.start_side = side
        self.start_offset_m = (0.0, -steps * 0.3e-3) if side == "right" else (-steps * 0.3e-3, 0.0)
        self.start_height_m = float(np.round(rng.uniform(*cfg.start_height_m), 4))
        bx, by = cfg.base_xy
        camera_pos = (bx + 0.25, by, 0.22)
        spec = base_spec("mulsa_packing", (bx, by), camera_pos, (bx, by, 0.06))
        self.bump_geoms = add_base(spec.body("scale"), self.geometry, (0.0, 0.0, SCALE_TOP_M / 2))
        peg = spec.worldbody.add_body(name="peg", pos=[bx, by, 0.2])
        peg.add_freejoint(name="peg_free")
        peg.add_geom(name="peg", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[PEG_RADIUS_M, PEG_HALF_HEIGHT_M],
                     mass=PEG_MASS_KG, rgba=[0.25, 0.45, 0.85, 1.0], friction=[0.5, 0.005, 0.0001],
                     solref=[0.004, 1.0])
        self.rig = MulsaRig(spec, "peg", cfg.sensors, seed)
        m = self.rig.model
        self._peg_geom = m.geom("peg").id
        self._bump_ids = {m.geom(n).id for n in self.bump_geoms}
        self._base_origin = np.array([bx, by, SCALE_TOP_M])  # base bottom centre in the world
        self.floor_z = float(self._base_origin[2] + FLOOR_M)
        self.rim_z = float(self._base_origin[2] + HEIGHT_M)
        self.steps = 0
        self.success = False

    # --- episode ------------------------------------------------------------------------------
    def reset(self) -> Observation:
        bx, by = self.config.base_xy
        ox, oy = self.start_offset_m
        bottom = self.rim_z + self.start_height_m
        tcp_z = bottom + 2 * PEG_HALF_HEIGHT_M - GRIP_BELOW_TOP_M
        tcp = tool_down_pose([bx + ox, by + oy, tcp_z])
        offset = np.array([0.0, 0.0, -(PEG_HALF_HEIGHT_M - GRIP_BELOW_TOP_M)])
        self.rig.place(tcp, offset, np.array([1.0, 0.0, 0.0, 0.0]), opening_m=2 * PEG_RADIUS_M)
        self._add_mics()
        self.steps, self.success = 0, False
        return self.rig.observe(RIGID_SHORE00)

    def _add_mics(self) -> None:
        base_geoms = [self.rig.model.geom(i).name for i in range(self.rig.model.ngeom)
                      if self.rig.model.geom_bodyid[i] == self.rig.model.body("base").id]
        materials = {n: "pla" for n in base_geoms}
        materials.update({n: self.geometry.material for n in self.bump_geoms})
        materials["peg"] = "pla"
        self.rig.add_microphone(materials, ["peg"], {"peg": 2 * PEG_HALF_HEIGHT_M})  # gripper mic
        self.rig.add_microphone(materials, base_geoms, {n: 2 * 0.06 for n in base_geoms})  # base mic

    def step(self, label: int) -> StepResult:
        """One action label: its delta applied to the commanded TCP (the dataset's action space)."""
        dx, dy, dz = packing_delta(label)
        target = self.rig.target
        assert target is not None, "reset() first"
        return self.step_to(mink.SE3.from_rotation_and_translation(target.rotation(),
                                                                   target.translation() + [dx, dy, dz]))

    def step_to(self, target: mink.SE3) -> StepResult:
        """One control step towards an absolute TCP target (the closed loop's path; `step` uses it too)."""
        assert self.rig.target is not None, "reset() first"
        self.rig.command(target)
        self.steps += 1
        obs = self.rig.observe(RIGID_SHORE00)
        self.success = self.peg_bottom_z() - self.floor_z <= self.config.success_tol_m
        info = {"bump_force_n": self.bump_force_n(), "peg_tilt_deg": self.peg_tilt_deg()}
        obs.extra.update(info)
        return StepResult(obs, self.success, self.success or self.steps >= self.config.max_steps, info)

    # --- privileged state (experts, tests, benchmarks) ------------------------------------------
    def peg_position(self) -> np.ndarray:
        return self.rig.data.xpos[self.rig.held].copy()

    def peg_in_base(self) -> np.ndarray:
        """Peg centre relative to the pocket centre (x, y) in metres."""
        return self.peg_position()[:2] - self._base_origin[:2]

    def peg_bottom_z(self) -> float:
        axis = self.rig.data.xmat[self.rig.held].reshape(3, 3)[:, 2]
        centre = self.peg_position()
        # lowest point of the (possibly tilted) cylinder
        return float(centre[2] - abs(axis[2]) * PEG_HALF_HEIGHT_M - np.hypot(axis[0], axis[1]) * PEG_RADIUS_M)

    def peg_tilt_deg(self) -> float:
        axis = self.rig.data.xmat[self.rig.held].reshape(3, 3)[:, 2]
        return float(np.degrees(np.arccos(min(abs(axis[2]), 1.0))))

    def bump_force_n(self) -> float:
        """Normal force between the peg and the bump now."""
        d, m = self.rig.data, self.rig.model
        total, f6 = 0.0, np.zeros(6)
        for i in range(d.ncon):
            g1, g2 = int(d.contact.geom1[i]), int(d.contact.geom2[i])
            if {g1, g2} & self._bump_ids and self._peg_geom in (g1, g2):
                mujoco.mj_contactForce(m, d, i, f6)
                total += abs(float(f6[0]))
        return total

    def close(self) -> None:
        self.rig.close()


"""Pouring (MULSA supplementary §4.2): pour 40 g of beads from a held 150 ml cup into a 250 ml cup on the
scale.

The Franka holds the 150 ml cup from its side (hand approaching along +y, pads on the front and back wall
faces, 35 mm above the floor), so φ turns the cup about the approach axis;
the 250 ml cup stands on the scale in front (+x). The held cup starts with 60 g or 100 g of beads
(110 g / 120 g for the generalisation test), tilted 0.4–1° (6–14 δφ) short of where its bed
starts to flow, its stream aimed 4–12 mm behind the fixed cup's centre. An action is one of 9 labels
(±δ or 0 on x and φ; δx = 0.3 mm, δφ = 0.07°): x moves the TCP, φ turns the cup about the world y axis
through the TCP, and −δφ tips it further (tilt = −φ). At test time the fixed cup is shifted 5–10 mm
(`cup_shift_m`).

Beads follow the discharge model of `flow.py`; their mass is physical in MuJoCo: the held cup's body
mass is cup + bed (so the pads' shear and the joint torques carry the load change) and the fixed cup's
is cup + landed beads (so the scale's force sensor reads them). Each step the cup microphone gets the
landing beads as a bead stream into an air column whose length shrinks with the pile (the pitch rises
as the cup fills); the gripper microphone hears the beads sliding out of the held cup.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

import mink
import mujoco
import numpy as np

from services.mulsa.actions import POURING_DPHI_RAD, pouring_delta
from sim_rig.audio.events import AirColumn, ContactEvent
from sim_rig.tasks.pouring.cups import FIXED_CUP, HELD_CUP, CupGeometry, add_cup
from sim_rig.tasks.pouring.flow import BeadMaterial, HeldBed, flight
from sim_rig.tasks.rig import (
    SCALE_TOP_M,
    SIDE_GRASP,
    MulsaRig,
    Observation,
    SensorConfig,
    StepResult,
    base_spec,
    side_grasp_pose,
)

TRAIN_START_GRAMS = ("60", "100")
TEST_START_GRAMS = ("110", "120")
GRASP_HEIGHT_M = 0.035  # TCP above the held cup's outer bottom
RIGID_SHORE00 = 100.0
TILT_SAME_RAD = 1e-9  # a target tilt this close to the commanded one is a hold (round-off of the rotation)


def tilt_of(rotation: np.ndarray) -> float:
    """The tilt about world +y of a side-grasp TCP rotation (inverse of `side_grasp_pose`'s tilt):
    R = R_y(tilt) · R_side, so R · R_sideᵀ is R_y(tilt); other rotations are projected away."""
    r_y = rotation @ SIDE_GRASP.T
    return math.atan2(r_y[0, 2], r_y[2, 2])


@dataclass(frozen=True)
class PouringConfig:
    cup_xy: tuple[float, float] = (0.52, -0.15)
    target_g: float = 40.0
    cup_shift_m: float = 0.0  # test condition: the fixed cup moved along x (0.005–0.010 in MULSA)
    start_offset_m: tuple[float, float] = (0.004, 0.012)  # stream aimed this far behind the fixed cup
    start_margin_steps: tuple[int, int] = (6, 14)  # δφ steps short of the flow onset at the start
    lip_above_rim_m: float = 0.03
    success_tol_g: float = 1.0
    settle_steps: int = 5  # steps with no flow and nothing in the air that end an episode after retracting
    max_steps: int = 900
    beads: BeadMaterial = field(default_factory=BeadMaterial)
    sensors: SensorConfig = field(default_factory=SensorConfig)


def default_config() -> PouringConfig:
    return PouringConfig()


@dataclass
class _Flight:
    arrival_s: float
    beads: int
    inside: bool


class PouringTask:
    name = "pouring"
    num_actions = 9

    def __init__(self, start_grams: float, seed: int = 0, config: PouringConfig | None = None) -> None:
        self.config = cfg = config or default_config()
        self.seed = seed
        self.start_grams = float(start_grams)
        self.rng = np.random.default_rng([seed, int(start_grams)])
        self.bed = HeldBed(HELD_CUP.inner_radius_m, HELD_CUP.height_m, self.start_grams, cfg.beads)
        cx, cy = cfg.cup_xy
        self.cup_xy = np.array([cx + cfg.cup_shift_m, cy])
        spec = base_spec("mulsa_pouring", (cx, cy), (cx + 0.45, cy - 0.05, 0.30), (cx - 0.05, cy, 0.10))
        fixed = spec.body("scale").add_body(name="fixed_cup", pos=[cfg.cup_shift_m, 0.0, SCALE_TOP_M / 2])
        add_cup(fixed, FIXED_CUP)
        held = spec.worldbody.add_body(name="held_cup", pos=[cx - 0.1, cy, 0.3])
        held.add_freejoint(name="held_free")
        add_cup(held, HELD_CUP)
        visual = {"contype": 0, "conaffinity": 0, "group": 1, "rgba": [0.95, 0.95, 0.9, 1.0]}
        # Visual bead piles and the falling stream (no collisions: the beads are the flow model's).
        fixed.add_geom(name="fixed_pile", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                       size=[FIXED_CUP.inner_radius_m - 1e-3, 1e-4, 0], pos=[0, 0, FIXED_CUP.floor_m], **visual)
        held.add_geom(name="held_pile", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                      size=[HELD_CUP.inner_radius_m - 1e-3, 1e-4, 0], pos=[0, 0, HELD_CUP.floor_m], mass=0, **visual)
        spec.worldbody.add_geom(name="stream", type=mujoco.mjtGeom.mjGEOM_CAPSULE, size=[0.002, 0.01, 0],
                                pos=[cx, cy, -1.0], **visual)
        self.rig = MulsaRig(spec, "held_cup", cfg.sensors, seed)
        m = self.rig.model
        self._held, self._fixed = m.body("held_cup").id, m.body("fixed_cup").id
        self._held_inertia = m.body_inertia[self._held].copy()
        self._fixed_inertia = m.body_inertia[self._fixed].copy()
        self._geoms = {n: m.geom(n).id for n in ("fixed_pile", "held_pile", "stream")}
        m.geom_rbound[self._geoms["stream"]] = 1.0
        self.fixed_floor_z = SCALE_TOP_M + FIXED_CUP.floor_m
        self.fixed_rim_z = SCALE_TOP_M + FIXED_CUP.floor_m + FIXED_CUP.height_m
        self.landed_beads = 0
        self.spilled_beads = 0
        self.in_flight: deque[_Flight] = deque()
        self.steps = 0
        self.poured_beads = 0  # beads that left the held cup this step
        self.quiet_steps = 0
        self.retracting = False

    @classmethod
    def from_variant(cls, variant: str, seed: int = 0, config: PouringConfig | None = None) -> PouringTask:
        return cls(float(variant), seed, config)

    # --- geometry -----------------------------------------------------------------------------
    @staticmethod
    def lip_offset(tilt: float, cup: CupGeometry = HELD_CUP) -> np.ndarray:
        """Pour lip relative to the TCP (world) with the cup tilted by `tilt` about +y."""
        local = np.array([cup.outer_radius_m, 0.0, cup.floor_m + cup.height_m - GRASP_HEIGHT_M])
        c, s = math.cos(tilt), math.sin(tilt)
        return np.array([c * local[0] + s * local[2], 0.0, -s * local[0] + c * local[2]])

    def tilt(self) -> float:
        """Measured tilt of the held cup about +y (rad), from its body axis."""
        axis = self.rig.data.xmat[self._held].reshape(3, 3)[:, 2]
        return float(math.atan2(axis[0], axis[2]))

    def lip_world(self) -> np.ndarray:
        r = self.rig.data.xmat[self._held].reshape(3, 3)
        local = np.array([HELD_CUP.outer_radius_m, 0.0, HELD_CUP.floor_m + HELD_CUP.height_m])
        return self.rig.data.xpos[self._held] + r @ local

    def pile_z(self) -> float:
        return self.fixed_floor_z + self.fixed_fill_m()

    def fixed_fill_m(self) -> float:
        grams = self.landed_beads * self.config.beads.bead_mass_g
        return grams / self.config.beads.bulk_g_per_m3 / (math.pi * FIXED_CUP.inner_radius_m**2)

    def landing(self, lip: np.ndarray | None = None, tilt: float | None = None) -> tuple[np.ndarray, float]:
        """Where beads leaving the lip now land (x, y) and their flight time."""
        lip = self.lip_world() if lip is None else lip
        tilt = self.tilt() if tilt is None else tilt
        return flight(lip, np.array([math.sin(tilt), 0.0, math.cos(tilt)]), self.pile_z(),
                      self.config.beads.exit_speed_mps)

    def lands_inside(self, xy: np.ndarray) -> bool:
        return float(np.hypot(*(xy - self.cup_xy))) < FIXED_CUP.inner_radius_m - self.config.beads.bead_diameter_m

    # --- episode ------------------------------------------------------------------------------
    def reset(self) -> Observation:
        cfg = self.config
        lo, hi = cfg.start_margin_steps
        tilt0 = self.bed.onset_tilt() - int(self.rng.integers(lo, hi + 1)) * POURING_DPHI_RAD
        lip = self.lip_offset(tilt0)
        lip_z = self.fixed_rim_z + cfg.lip_above_rim_m
        aim = self.cup_xy[0] - self.rng.uniform(*cfg.start_offset_m)
        # beads leaving a lip at (x, lip_z) land `reach` further along x
        reach = flight(np.array([0.0, 0.0, lip_z]), np.array([math.sin(tilt0), 0.0, math.cos(tilt0)]),
                       self.fixed_floor_z, cfg.beads.exit_speed_mps)[0][0]
        steps = round((aim - reach - lip[0] - cfg.cup_xy[0]) / 0.3e-3)
        tcp = np.array([cfg.cup_xy[0] + steps * 0.3e-3, self.cup_xy[1], lip_z - lip[2]])
        pose = side_grasp_pose(tcp, tilt_about_y=tilt0)
        c, s = math.cos(tilt0 / 2), math.sin(tilt0 / 2)
        held_offset = -np.array([math.sin(tilt0), 0.0, math.cos(tilt0)]) * GRASP_HEIGHT_M
        self._set_masses()
        self.rig.place(pose, held_offset, np.array([c, 0.0, s, 0.0]), opening_m=2 * HELD_CUP.outer_radius_m)
        self.tilt_cmd = tilt0
        self._add_mics()
        self._update_visuals(False, None)
        return self._observe()

    def _add_mics(self) -> None:
        materials = {n: "paper_cup" for n in HELD_CUP.geom_names() + FIXED_CUP.geom_names()}
        # The pour's sound is the beads (added per step); MuJoCo contacts (the held cup on the pads, a cup
        # knocking the other) are sampled every 2 ms, which halves the cost of the held cup's many contacts.
        self.gripper_mic = self.rig.add_microphone(materials, HELD_CUP.geom_names(),
                                                   {n: 2 * HELD_CUP.outer_radius_m for n in HELD_CUP.geom_names()},
                                                   observe_every=2)
        self.cup_mic = self.rig.add_microphone(materials, FIXED_CUP.geom_names(),
                                               {n: 2 * FIXED_CUP.outer_radius_m for n in FIXED_CUP.geom_names()},
                                               observe_every=2)

    def step(self, label: int) -> StepResult:
        """One action label: δx on the commanded TCP, −δφ tips the cup further (the dataset's action space)."""
        dx, dphi = pouring_delta(label)
        target = self.rig.target
        assert target is not None, "reset() first"
        pos = target.translation() + np.array([dx, 0.0, 0.0])
        return self.step_to(side_grasp_pose(pos, tilt_about_y=self.tilt_cmd - dphi))

    def step_to(self, target: mink.SE3) -> StepResult:
        """One control step towards an absolute TCP target (the closed loop's path; `step` uses it too).
        The cup turns only about world y through the TCP: the target's rotation is read as that tilt
        (`tilt_of`) and any other rotation in it is dropped."""
        assert self.rig.target is not None, "reset() first"
        tilt = tilt_of(target.rotation().as_matrix())
        if abs(tilt - self.tilt_cmd) < TILT_SAME_RAD:
            tilt = self.tilt_cmd  # a hold: keep the commanded tilt exact
        if tilt < self.tilt_cmd and self.poured_g() > 0:  # turning back (+δφ: the tilt falls) after a pour
            self.retracting = True
        self.tilt_cmd = tilt
        self.rig.command(side_grasp_pose(target.translation(), tilt_about_y=tilt))
        self.steps += 1
        self._pour(self.rig.dt)
        obs = self._observe()
        flowing = self.poured_beads > 0 or bool(self.in_flight)
        self.quiet_steps = 0 if flowing else self.quiet_steps + 1
        finished = self.retracting and self.quiet_steps >= self.config.settle_steps
        error = self.landed_g() - self.config.target_g
        success = finished and abs(error) <= self.config.success_tol_g
        return StepResult(obs, success, finished or self.steps >= self.config.max_steps, obs.extra)

    def _pour(self, dt: float) -> None:
        """One control step of the bead flow: discharge, flight, landing; masses and sounds follow."""
        now = float(self.rig.data.time)
        tilt = self.tilt()
        n = self.bed.pour(tilt, dt, self.rng)
        self.poured_beads = n
        landing_xy = None
        if n:
            landing_xy, t_flight = self.landing(tilt=tilt)
            self.in_flight.append(_Flight(now + t_flight, n, self.lands_inside(landing_xy)))
        arrived = 0
        while self.in_flight and self.in_flight[0].arrival_s <= now + 1e-9:
            f = self.in_flight.popleft()
            if f.inside:
                self.landed_beads += f.beads
                arrived += f.beads
            else:
                self.spilled_beads += f.beads
        self._set_masses()
        self._update_visuals(n > 0, landing_xy)
        mujoco.mj_forward(self.rig.model, self.rig.data)  # the scale reads the new load now
        bead = self.config.beads
        kg, r = bead.bead_mass_g / 1000.0, bead.bead_diameter_m / 2
        if arrived:
            drop = max(self.lip_world()[2] - self.pile_z(), 0.0)
            self.cup_mic.extra.append(ContactEvent(
                now - dt, "bead", "paper_cup", normal_speed_mps=math.sqrt(2 * 9.81 * drop) + 0.05, mass_kg=kg,
                radius_m=r, duration_s=dt, rate_hz=arrived / dt, partner="ceramic_cup",
                air=AirColumn(height_m=FIXED_CUP.height_m, radius_m=FIXED_CUP.inner_radius_m,
                              fill_m=self.fixed_fill_m())))
        if n:
            self.gripper_mic.extra.append(ContactEvent(
                now - dt, "bead", "paper_cup", normal_speed_mps=0.2, mass_kg=kg, radius_m=r, duration_s=dt,
                rate_hz=n / dt, partner="ceramic_cup", gain=0.3,
                air=AirColumn(height_m=HELD_CUP.height_m, radius_m=HELD_CUP.inner_radius_m,
                              fill_m=min(self.bed.fill_m(), HELD_CUP.height_m))))

    def _set_masses(self) -> None:
        m = self.rig.model
        held = HELD_CUP.mass_kg + self.bed.grams / 1000.0
        fixed = FIXED_CUP.mass_kg + self.landed_g() / 1000.0
        m.body_mass[self._held] = held
        m.body_inertia[self._held] = self._held_inertia * held / HELD_CUP.mass_kg
        m.body_mass[self._fixed] = fixed
        m.body_inertia[self._fixed] = self._fixed_inertia * fixed / FIXED_CUP.mass_kg

    def _update_visuals(self, flowing: bool, landing_xy: np.ndarray | None) -> None:
        m = self.rig.model
        for name, fill, floor in (("fixed_pile", self.fixed_fill_m(), FIXED_CUP.floor_m),
                                  ("held_pile", min(self.bed.fill_m(), HELD_CUP.height_m), HELD_CUP.floor_m)):
            g = self._geoms[name]
            m.geom_size[g, 1] = max(fill / 2, 1e-4)
            m.geom_pos[g, 2] = floor + fill / 2
        g = self._geoms["stream"]
        if not flowing or landing_xy is None:
            m.geom_pos[g] = [0.0, 0.0, -1.0]  # under the floor, out of every camera's view
            return
        top = self.lip_world()
        bottom = np.array([landing_xy[0], landing_xy[1], self.pile_z()])
        axis = bottom - top
        length = float(np.linalg.norm(axis))
        m.geom_pos[g] = (top + bottom) / 2
        m.geom_size[g, 1] = max(length / 2, 1e-3)
        quat = np.zeros(4)
        mujoco.mju_quatZ2Vec(quat, axis / max(length, 1e-9))
        m.geom_quat[g] = quat

    def _observe(self) -> Observation:
        obs = self.rig.observe(RIGID_SHORE00)
        obs.extra.update({"poured_g": self.landed_g(), "held_g": self.bed.grams, "spilled_g": self.spilled_g(),
                          "tilt_deg": math.degrees(self.tilt()), "flow_beads": float(self.poured_beads)})
        return obs

    # --- privileged state ---------------------------------------------------------------------
    def landed_g(self) -> float:
        return self.landed_beads * self.config.beads.bead_mass_g

    def poured_g(self) -> float:
        return self.landed_g() + self.spilled_g() + sum(f.beads for f in self.in_flight) * self.config.beads.bead_mass_g

    def spilled_g(self) -> float:
        return self.spilled_beads * self.config.beads.bead_mass_g

    def in_flight_inside_g(self) -> float:
        return sum(f.beads for f in self.in_flight if f.inside) * self.config.beads.bead_mass_g

    def summary(self) -> dict[str, float]:
        error = self.landed_g() - self.config.target_g
        return {"start_g": self.start_grams, "target_g": self.config.target_g, "poured_g": round(self.landed_g(), 3),
                "spilled_g": round(self.spilled_g(), 3), "pour_error_g": round(error, 3),
                "cup_shift_m": self.config.cup_shift_m}

    def close(self) -> None:
        self.rig.close()


"""Contact events from a MuJoCo simulation, for one contact microphone.

Call `observe(data)` after every `mj_step` (before any further `mj_forward`: then `data.contact`
and the body velocities in `data.cvel` both describe the state the step started from, so a contact
seen for the first time still carries its approach speed), and `pop_events(duration_s)` once per
control step. A contact pair seen for the first time with an approach speed above `impact_speed`
becomes an impact at its physics time; a pair that slides faster than `slip_speed` becomes one
scrape event per control step with the mean normal force and slip speed over the step.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import mujoco
import numpy as np

from sim_rig.audio.events import ContactEvent, EventKind
from sim_rig.audio.materials import Material

_CURVED = {int(mujoco.mjtGeom.mjGEOM_SPHERE), int(mujoco.mjtGeom.mjGEOM_CAPSULE),
           int(mujoco.mjtGeom.mjGEOM_CYLINDER), int(mujoco.mjtGeom.mjGEOM_ELLIPSOID)}


@dataclass
class _Slide:
    force_sum: float = 0.0
    slip_sum: float = 0.0
    steps: int = 0


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise a × b for N×3 arrays; np.cross costs ~10× more on the few rows of one step."""
    return a[:, [1, 2, 0]] * b[:, [2, 0, 1]] - a[:, [2, 0, 1]] * b[:, [1, 2, 0]]


_NO_ROWS = np.empty(0, dtype=np.int64)
SLIP_EVERY = 4  # physics steps between slip samples of a contact that persists (the mean is what counts)


class ContactEventSource:
    """Turns the contacts of the geoms a microphone listens to into `ContactEvent`s.

    `materials` maps geom names to acoustic materials (unmapped geoms use `default_material`);
    `listen` names the geoms whose body the microphone is mounted on (the base, the cup, the peg).
    `sizes` optionally gives the size of a listened body (m), which scales its modes.
    """

    def __init__(self, model: mujoco.MjModel, materials: Mapping[str, str | Material], listen: Iterable[str],
                 sizes: Mapping[str, float] | None = None, default_material: str | Material = "pla",
                 impact_speed: float = 0.01, slip_speed: float = 2e-3, default_radius_m: float = 0.02,
                 gain: float = 1.0) -> None:
        self.model = model
        self.impact_speed = impact_speed
        self.slip_speed = slip_speed
        self.gain = gain
        self._material: list[str | Material] = [default_material] * model.ngeom
        for name, mat in materials.items():
            self._material[self._geom_id(name)] = mat
        self._listen = np.zeros(model.ngeom, dtype=bool)
        for name in listen:
            self._listen[self._geom_id(name)] = True
        self._size: dict[int, float] = {self._geom_id(n): float(s) for n, s in (sizes or {}).items()}
        curved = np.isin(model.geom_type, list(_CURVED))
        # 1/R of each geom's contact surface: curved primitives by their radius, flat ones 0.
        self._inv_radius = np.where(curved, 1.0 / np.maximum(model.geom_size[:, 0], 1e-6), 0.0)
        self._default_radius = default_radius_m
        self._force = np.zeros(6)
        self._timestep = model.opt.timestep
        self._steps = 0
        # The last step's contact geoms (as bytes) and its rows with a listened geom. A step with the very same
        # list has the same pairs, and `_active` holds them whichever way that step went: ~3.5 µs, not ~14.
        self._last_geoms: bytes | None = None
        self._last_rows = _NO_ROWS
        self._active: set[tuple[int, int]] = set()
        self._slides: dict[tuple[int, int], _Slide] = {}
        self._impacts: list[ContactEvent] = []
        self._window_start: float | None = None

    def _geom_id(self, name: str) -> int:
        gid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_GEOM, name)
        if gid < 0:
            raise KeyError(f"no geom named {name!r} in the model")
        return int(gid)

    def observe(self, data: mujoco.MjData, time_s: float | None = None) -> None:
        """Record this physics step's contacts (time defaults to the start of the step just taken)."""
        m = self.model
        t = data.time - self._timestep if time_s is None else time_s
        if self._window_start is None:
            self._window_start = t
        self._steps += 1
        geoms = data.contact.geom  # ncon × 2
        same = geoms.tobytes()
        if same == self._last_geoms:  # most steps: the contact list of the step before, geom for geom
            rows = self._last_rows
            if self._steps % SLIP_EVERY or not rows.size:
                return  # its pairs are the active ones: no impact possible; slip is sampled every SLIP_EVERY steps
        else:
            rows = _NO_ROWS
            if len(geoms):
                listened = self._listen[geoms]
                if listened.any():  # mostly no listened geom touches anything (one cheap test, not a row search)
                    rows = np.flatnonzero(listened[:, 0] | listened[:, 1])
            self._last_geoms, self._last_rows = same, rows
            if self._steps % SLIP_EVERY and self._unchanged(geoms, rows):
                return
        pairs: dict[tuple[int, int], list[float]] = {}  # (listened geom, other) → [force, approach, slip]
        if rows.size:
            rel_n, rel_t = self._relative_velocity(data, rows)
            for r, vn, vt in zip(rows.tolist(), rel_n.tolist(), rel_t.tolist(), strict=True):
                g1, g2 = (int(g) for g in geoms[r])
                key = (g1, g2) if self._listen[g1] else (g2, g1)
                mujoco.mj_contactForce(m, data, r, self._force)
                pair = pairs.setdefault(key, [0.0, 0.0, 0.0])
                pair[0] += abs(float(self._force[0]))  # several contact points of one pair add up
                pair[1] = max(pair[1], -vn)
                pair[2] = max(pair[2], vt)
        for key, (normal, approach, slip) in pairs.items():
            if key not in self._active and approach > self.impact_speed:
                self._impacts.append(self._event(t, "impact", key, normal, approach, slip))
            if slip > self.slip_speed and normal > 0:
                slide = self._slides.setdefault(key, _Slide())
                slide.force_sum += normal
                slide.slip_sum += slip
                slide.steps += 1
        self._active = set(pairs)

    def _unchanged(self, geoms: np.ndarray, rows: np.ndarray) -> bool:
        keys = {(g1, g2) if self._listen[g1] else (g2, g1) for g1, g2 in geoms[rows].tolist()} if rows.size else set()
        return keys == self._active

    def pop_events(self, duration_s: float, time_s: float | None = None) -> list[ContactEvent]:
        """Impacts since the last call, plus one scrape per sliding pair covering the control step."""
        start = self._window_start if time_s is None else time_s
        events = self._impacts
        if start is not None:
            for key, slide in sorted(self._slides.items()):
                mean_force = slide.force_sum / slide.steps
                mean_slip = slide.slip_sum / slide.steps
                events.append(self._event(start, "scrape", key, mean_force, 0.0, mean_slip, duration_s))
        self._impacts, self._slides, self._window_start = [], {}, None
        return sorted(events, key=lambda e: e.time_s)

    def _event(self, t: float, kind: EventKind, key: tuple[int, int], normal: float, speed: float, slip: float,
               duration_s: float = 0.0) -> ContactEvent:
        ear, other = key
        inv_r = self._inv_radius[ear] + self._inv_radius[other]
        return ContactEvent(
            time_s=float(t), kind=kind, material=self._material[ear], partner=self._material[other],
            normal_force_n=float(normal), normal_speed_mps=float(speed), slip_speed_mps=float(slip),
            mass_kg=self._reduced_mass(ear, other), radius_m=1.0 / inv_r if inv_r > 0 else self._default_radius,
            size_m=self._size.get(ear), duration_s=duration_s, track=f"geom{ear}-geom{other}", gain=self.gain,
        )

    def _reduced_mass(self, g1: int, g2: int) -> float:
        """m₁m₂/(m₁+m₂) of the two bodies; the world (and anything welded to it) counts as infinite."""
        masses = []
        for g in (g1, g2):
            body = int(self.model.geom_bodyid[g])
            fixed = body == 0 or self.model.body_weldid[body] == 0
            masses.append(np.inf if fixed else float(self.model.body_mass[body]))
        m1, m2 = masses
        if np.isinf(m1) and np.isinf(m2):
            return 1.0
        if np.isinf(m1) or np.isinf(m2):
            return m2 if np.isinf(m1) else m1
        return m1 * m2 / (m1 + m2)

    def _relative_velocity(self, data: mujoco.MjData, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Normal (negative: approaching) and tangential speed of geom1's body relative to geom2's."""
        m = self.model
        geoms = np.asarray(data.contact.geom)[rows]
        pos = np.asarray(data.contact.pos)[rows]
        frame = np.asarray(data.contact.frame)[rows].reshape(-1, 3, 3)
        vel = []
        for side in (0, 1):
            body = m.geom_bodyid[geoms[:, side]]
            cvel = data.cvel[body]  # [ω, v] at the subtree centre of mass of each body's root
            com = data.subtree_com[m.body_rootid[body]]
            vel.append(cvel[:, 3:] + _cross(cvel[:, :3], pos - com))
        rel = vel[0] - vel[1]
        # The contact normal points from geom1 to geom2: geom1 approaches while rel·n > 0.
        vn = -np.einsum("ij,ij->i", rel, frame[:, 0])
        vt = np.linalg.norm(rel + vn[:, None] * frame[:, 0], axis=1)
        return vn, vt

"""The rig's simulated devices on the arm: the arm itself (Cartesian controller), the GelSight pad, and
the wrist wrench. Each reads or drives the shared `World`; none owns physics stepping."""

from __future__ import annotations

import mujoco
import numpy as np

from sim_rig.audio.materials import material_for_shore00
from sim_rig.audio.mujoco_contacts import ContactEventSource
from sim_rig.audio.synth import ContactAudio
from sim_rig.control.cartesian import CartesianController
from sim_rig.robots import robot
from sim_rig.tactile.config import GelSightConfig, default_config
from sim_rig.tactile.gelsight import GelSightSim, TactilePress
from sim_rig.touch import GapSensor

ARM_PREFIX = "arm/"
GEL_SITE = "gelsight"
GEL_PAD_GEOM = "gelsight_pad"
RIGID_SHORE00 = 100.0  # the table and anything not in the scene file


class ArmDevice:
    """The arm: a Cartesian controller ticked by the world, and its joint state."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, robot_name: str) -> None:
        self.info = robot(robot_name)
        self.controller = CartesianController(model, data, robot_name, prefix=ARM_PREFIX)
        self.model, self.data = model, data
        self._qpos = [model.joint(n).qposadr[0] for n in self.info.joint_names(ARM_PREFIX)]
        self._dofs = [model.joint(n).dofadr[0] for n in self.info.joint_names(ARM_PREFIX)]

    @property
    def control_dt(self) -> float:
        return self.controller.control_dt

    def joint_state(self) -> tuple[list[str], np.ndarray, np.ndarray, np.ndarray]:
        """(names, position rad, velocity rad/s, actuator torque N·m)."""
        return (list(self.info.joints), self.data.qpos[self._qpos].copy(), self.data.qvel[self._dofs].copy(),
                self.data.qfrc_actuator[self._dofs].copy())


class TactileDevice:
    """The GelSight pad: ray-cast the surface in front of the gel, render it with hardness physics."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, hardness_by_body: dict[str, float],
                 config: GelSightConfig | None = None, seed: int = 0) -> None:
        self.model, self.data = model, data
        self.config = config or default_config()
        self.sim = GelSightSim(self.config, seed)
        self.site = model.site(ARM_PREFIX + GEL_SITE).id
        self.pad = model.geom(ARM_PREFIX + GEL_PAD_GEOM).id
        # Rays on a quarter-resolution grid (0.23 mm pitch): the gel smooths over ~1.5 mm, `press`
        # resamples, and the image matches a full-resolution cast to within the camera noise, at a
        # quarter of the cost (ray casts into meshes dominate a frame: ~5 ms here against ~20 ms).
        rows, cols = self.config.native_shape
        self.gap = GapSensor(model, area_mm=self.config.sensing_mm, shape=(rows // 4, cols // 4))
        self._geom_shore = np.full(model.ngeom, RIGID_SHORE00)
        for body_name, shore00 in hardness_by_body.items():
            body = model.body(body_name).id
            self._geom_shore[model.geom_bodyid == body] = shore00

    def gap_mm(self) -> np.ndarray:
        return self.gap.gap_mm(self.data, self.data.site_xpos[self.site], self.data.site_xmat[self.site].reshape(3, 3))

    def frame(self) -> TactilePress:
        if not self.pad_in_contact():  # nothing can dent the gel: skip the ray casts (half of a frame's cost)
            return self.sim.unloaded(RIGID_SHORE00)
        gap = self.gap_mm()
        touched = self.gap.geom_at_min()
        shore00 = float(self._geom_shore[touched]) if touched >= 0 else RIGID_SHORE00
        return self.sim.press(gap, shore00)

    def reference(self) -> np.ndarray:
        return self.sim.reference()

    def pad_in_contact(self) -> bool:
        """Whether the last physics step found the pad's box meeting anything. Its front face is the gel and it
        spans the sensing area, so without such a contact no surface lies behind the gel plane there, and the
        gap map has no interpenetration (the hull a mesh collides with holds the mesh the rays hit)."""
        return bool(np.any(self.data.contact.geom[: self.data.ncon] == self.pad))


def pad_wrench(model: mujoco.MjModel, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
    """Force (N) and torque (N·m) that contacts exert on the gel pad, in the pad's site frame — what a
    tared wrist force-torque sensor reads."""
    pad = model.geom(ARM_PREFIX + GEL_PAD_GEOM).id
    site = model.site(ARM_PREFIX + GEL_SITE).id
    rotation = data.site_xmat[site].reshape(3, 3)
    origin = data.site_xpos[site]
    force, torque = np.zeros(3), np.zeros(3)
    local = np.zeros(6)
    for i in range(data.ncon):
        contact = data.contact[i]
        if pad not in (contact.geom1, contact.geom2):
            continue
        mujoco.mj_contactForce(model, data, i, local)
        frame = contact.frame.reshape(3, 3)  # rows: contact normal and tangents, world frame
        world_force = frame.T @ local[:3]
        if contact.geom1 == pad:  # the contact force acts on geom2; the pad gets the opposite
            world_force = -world_force
        force += world_force
        torque += np.cross(contact.pos - origin, world_force)
    return rotation.T @ force, rotation.T @ torque


class AudioDevice:
    """A contact microphone on the pad's body: contact events from physics, synthesised at 44.1 kHz."""

    SAMPLE_RATE = 44100

    def __init__(self, model: mujoco.MjModel, hardness_by_body: dict[str, float], seed: int = 0,
                 start_time_s: float = 0.0) -> None:
        materials: dict[str, object] = {"table": "wood", ARM_PREFIX + GEL_PAD_GEOM: "gel"}
        for body_name, shore00 in hardness_by_body.items():
            body = model.body(body_name).id
            for geom in np.flatnonzero(model.geom_bodyid == body):
                materials[model.geom(int(geom)).name] = material_for_shore00(shore00)
        self.events = ContactEventSource(model, materials, listen=[ARM_PREFIX + GEL_PAD_GEOM])
        self.synth = ContactAudio(self.SAMPLE_RATE, seed=seed, start_time_s=start_time_s)
        self._carry = 0.0

    def observe(self, data: mujoco.MjData) -> None:
        """After every physics step."""
        self.events.observe(data)

    def read(self, seconds: float) -> np.ndarray:
        """This step's audio, float32 mono in [−1, 1]; sample counts carry fractions across steps."""
        self.synth.extend(self.events.pop_events(seconds))
        exact = seconds * self.SAMPLE_RATE + self._carry
        n = int(exact)
        self._carry = exact - n
        return self.synth.read(n)

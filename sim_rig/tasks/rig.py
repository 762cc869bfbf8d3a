"""The MULSA rig shared by both tasks: the Franka on the table, a held object in its gripper, the scale,
two cameras, the left finger's GelSight, two contact microphones and the joint torques.

A task builds its own bodies into the spec (`TaskScene.build`), then `MulsaRig` owns model and data,
turns each 10 Hz Cartesian command into joint targets with mink (one small IK solve per control step,
interpolated over the physics steps), and reads every sensor once per control step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mink
import mujoco
import numpy as np
from scipy.spatial.transform import Rotation

from sim_rig.audio.mujoco_contacts import ContactEventSource
from sim_rig.audio.synth import ContactAudio
from sim_rig.camera import RgbdCamera
from sim_rig.devices import ARM_PREFIX
from sim_rig.robots import kinematic_model, robot
from sim_rig.scene import CameraSpec, ScaleSpec, Scene
from sim_rig.tactile.config import GelSightConfig, default_config
from sim_rig.tactile.gelsight import GelSightSim
from sim_rig.touch import GapSensor
from sim_rig.world import CAMERA_NAME, SCALE_HALF_HEIGHT_M, build_spec

ROBOT = "franka_panda"
WRIST_CAMERA = "wrist_cam"
AUDIO_RATE = 44100
SCALE_TOP_M = 2 * SCALE_HALF_HEIGHT_M
# Finger pads: stiff enough to hold a grasp, soft enough that a 20 N grip sinks the held object ~0.5 mm
# into the gel, which is the imprint the GelSight image is made from (a real Mini shows a clear stripe).
PAD_SOLREF = (-20000.0, -200.0)
GEL_SHEAR_MODULUS_MPA = 0.43 / 3.0  # G = E / (2 (1 + ν)) for the incompressible gel (ν = 0.5)
GEL_THICKNESS_MM = 3.0
MOVE_FRACTION = 0.3  # share of a control step over which the arm makes the commanded move
# The side grasp's hand axes in the world (columns: hand x, y, z): approaching along +y, fingers along x.
SIDE_GRASP = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])


@dataclass(frozen=True)
class SensorConfig:
    """Sizes of the recorded streams (H×W of every image stream; MULSA resizes to its own input), the
    control rate, the grip, and how stiff the arm's joint servos are."""

    image_hw: tuple[int, int] = (96, 128)
    tactile_hw: tuple[int, int] = (96, 128)
    gap_grid: tuple[int, int] = (24, 32)  # ray grid over the pad; the gel smooths over ~1.5 mm anyway
    control_hz: float = 10.0
    grip_force_n: float = 20.0
    # Scale on the arm's joint servo gains (damping ratio kept). 1: the stiff position servo, ~20 N per mm
    # pushed past a contact, so a reaction one step late passes the arm service's 30 N limit; 0.3: ~6 N/mm,
    # nearer a Franka under Cartesian impedance control (benchmarks.mulsa_tasks, "peak wrist force").
    arm_stiffness: float = 1.0


@dataclass
class Observation:
    """Everything the rig records at one control step."""

    table: np.ndarray  # H×W×3 uint8
    wrist: np.ndarray  # H×W×3 uint8
    tactile: np.ndarray  # H×W×3 uint8, left finger
    audio: np.ndarray  # 2×n float32: [gripper mic, base/cup mic], this step's samples at 44.1 kHz
    scale_g: float
    torques: np.ndarray  # 7 float32, N·m
    pose: np.ndarray  # 6 float32: x, y, z (m), roll, pitch, yaw (rad) of the TCP
    shear_mm: np.ndarray  # 2 float32, gel shear of the left pad (x, y in mm)
    extra: dict[str, float] = field(default_factory=dict)
    depth: dict[str, np.ndarray] = field(default_factory=dict)  # camera → H×W float32 m (free with the colour pass)


@dataclass
class StepResult:
    observation: Observation
    success: bool
    done: bool
    info: dict[str, float]


def base_spec(name: str, scale_xy: tuple[float, float], camera_pos: tuple[float, float, float],
              camera_target: tuple[float, float, float], scale_half_m: float = 0.09) -> mujoco.MjSpec:
    """Table, table camera, scale and the Franka (reusing the rig's world builder), plus a wrist camera."""
    scene = Scene(name=name, camera=CameraSpec(position=camera_pos, target=camera_target),
                  scale=ScaleSpec(x=scale_xy[0], y=scale_xy[1], half_size_m=scale_half_m), arm=ROBOT, objects=[])
    spec = build_spec(scene)
    # Grasps hold by friction: an elliptic cone with a high impratio keeps soft pad contacts from creeping.
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = 20.0
    spec.option.noslip_iterations = 3  # and the noslip pass removes the residual creep of a held cup's twist
    hand = spec.body(ARM_PREFIX + "hand")
    # On a bracket 6.5 cm off the finger plane, looking down past the fingertips (hand +z points at them).
    pos = np.array([0.065, 0.0, 0.07])
    look = np.array([0.0, 0.0, 0.20]) - pos
    z_cam = -look / np.linalg.norm(look)
    x_cam = np.array([0.0, 1.0, 0.0])
    y_cam = np.cross(z_cam, x_cam)
    hand.add_camera(name=WRIST_CAMERA, pos=pos.tolist(), xyaxes=[*x_cam.tolist(), *y_cam.tolist()], fovy=70.0)
    for side in ("left_pad", "right_pad"):
        pad = spec.geom(ARM_PREFIX + side)
        pad.solref = list(PAD_SOLREF)
        pad.priority = 1  # the pads' contact parameters win over the held object's
    return spec


class ArmIK:
    """Joint targets for a TCP pose with mink: warm-started from the last command, a few QP steps."""

    def __init__(self, q0: np.ndarray) -> None:
        self.info = robot(ROBOT)
        self.config = mink.Configuration(kinematic_model(ROBOT), np.asarray(q0, float))
        self.frame = mink.FrameTask(self.info.tcp_site, "site", position_cost=1.0, orientation_cost=1.0,
                                    lm_damping=1e-3)
        self.posture = mink.PostureTask(self.config.model, cost=1e-3)
        self.limits = [mink.ConfigurationLimit(self.config.model)]

    def solve(self, target: mink.SE3, iterations: int = 4, tol: float = 2e-5) -> np.ndarray:
        self.frame.set_target(target)
        self.posture.set_target(self.config.q)
        for _ in range(iterations):
            velocity = mink.solve_ik(self.config, [self.frame, self.posture], 1.0, "daqp", damping=1e-5,
                                     limits=self.limits)
            self.config.integrate_inplace(velocity, 1.0)
            err = self.frame.compute_error(self.config)
            if np.linalg.norm(err[:3]) < tol and np.linalg.norm(err[3:]) < 1e-4:
                break
        return self.config.q.copy()

    def tcp(self) -> mink.SE3:
        return self.config.get_transform_frame_to_world(self.info.tcp_site, "site")


def pose6(position: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    rpy = Rotation.from_matrix(rotation).as_euler("xyz")
    return np.concatenate([position, rpy]).astype(np.float32)


class Microphone:
    """A contact microphone: contact events of the geoms it is mounted on, synthesised at 44.1 kHz."""

    def __init__(self, model: mujoco.MjModel, materials: dict[str, str], listen: list[str],
                 sizes: dict[str, float], seed: int, start_time_s: float, observe_every: int = 1) -> None:
        self.events = ContactEventSource(model, materials, listen, sizes=sizes)
        self.observe_every = observe_every  # physics steps between contact samples (1: every step)
        self.synth = ContactAudio(AUDIO_RATE, seed=seed, start_time_s=start_time_s)
        self.extra: list = []

    def read(self, seconds: float) -> np.ndarray:
        self.synth.extend(self.events.pop_events(seconds))
        self.synth.extend(self.extra)
        self.extra = []
        return self.synth.read(round(seconds * AUDIO_RATE))


def soften_servos(model: mujoco.MjModel, actuators: np.ndarray, scale: float) -> None:
    """Scale the stiffness kp of position ACTUATORS by SCALE and their damping kv by √SCALE, which keeps
    each servo's damping ratio (MuJoCo's position actuator: force = kp·(ctrl − q) − kv·q̇)."""
    if scale <= 0:
        raise ValueError(f"arm stiffness scale must be positive, got {scale}")
    model.actuator_gainprm[actuators, 0] *= scale
    model.actuator_biasprm[actuators, 1] *= scale
    model.actuator_biasprm[actuators, 2] *= math.sqrt(scale)


class MulsaRig:
    """Model, data and sensors of one episode. Not thread-safe; one per process."""

    def __init__(self, spec: mujoco.MjSpec, held_body: str, sensors: SensorConfig, seed: int,
                 tactile_config: GelSightConfig | None = None) -> None:
        self.spec, self.sensors = spec, sensors
        self.model = spec.compile()
        self.data = mujoco.MjData(self.model)
        self.info = robot(ROBOT)
        m = self.model
        self._qadr = np.array([m.joint(n).qposadr[0] for n in self.info.joint_names(ARM_PREFIX)])
        self._dadr = np.array([m.joint(n).dofadr[0] for n in self.info.joint_names(ARM_PREFIX)])
        self._act = np.array([m.actuator(n).id for n in self.info.actuator_names(ARM_PREFIX)])
        self._gripper = m.actuator(ARM_PREFIX + "gripper").id
        self._fingers = [m.joint(ARM_PREFIX + f"finger_joint{i}").qposadr[0] for i in (1, 2)]
        self._tcp = m.site(ARM_PREFIX + "tcp").id
        self._pad_site = m.site(ARM_PREFIX + "left_pad").id
        self._pad_geom = m.geom(ARM_PREFIX + "left_pad").id
        self.held = m.body(held_body).id
        self._arm_bodies = frozenset(i for i in range(m.nbody) if m.body(i).name.startswith(ARM_PREFIX))
        self._held_free = m.body_jntadr[self.held]
        soften_servos(m, self._act, sensors.arm_stiffness)
        self.substeps = max(1, round(1.0 / sensors.control_hz / m.opt.timestep))
        self.dt = self.substeps * m.opt.timestep
        self.seed = seed
        self.ik: ArmIK | None = None
        self.q_cmd = np.array(self.info.home)
        self.target: mink.SE3 | None = None
        cfg = tactile_config or default_config()
        h, w = sensors.tactile_hw
        cfg = cfg.model_copy(update={"output_shape": (h, w), "native_shape": sensors.gap_grid})
        self.gelsight = GelSightSim(cfg, seed)
        self.gap = GapSensor(m, area_mm=cfg.sensing_mm, shape=sensors.gap_grid)
        self._cameras: dict[str, RgbdCamera] = {}
        self.mics: list[Microphone] = []
        self._scale_sensor = m.sensor("scale_force").adr[0]
        self._tare_n = 0.0
        self._scale_rng = np.random.default_rng([seed, 7])
        self._force6 = np.zeros(6)

    # --- start --------------------------------------------------------------------------------
    def place(self, tcp_pose: mink.SE3, held_offset: np.ndarray, held_quat: np.ndarray, opening_m: float) -> None:
        """Start the episode with the TCP at `tcp_pose`, the held body at tcp + `held_offset` (world),
        the fingers on it, the grip closing with `grip_force_n`; then let it settle."""
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        ik = ArmIK(np.array(self.info.home))
        q = ik.solve(tcp_pose, iterations=200, tol=1e-6)
        self.ik, self.q_cmd, self.target = ik, q, tcp_pose
        d.qpos[self._qadr] = q
        d.ctrl[self._act] = q
        for adr in self._fingers:
            d.qpos[adr] = opening_m / 2
        adr = m.jnt_qposadr[self._held_free]
        d.qpos[adr:adr + 3] = tcp_pose.translation() + held_offset
        d.qpos[adr + 3:adr + 7] = held_quat
        kp = float(m.actuator_gainprm[self._gripper, 0])
        d.ctrl[self._gripper] = max(opening_m - self.sensors.grip_force_n / kp, 0.0)
        mujoco.mj_forward(m, d)
        for _ in range(300):
            mujoco.mj_step(m, d)
        self._tare_n = self._scale_force_n()

    def add_microphone(self, materials: dict[str, str], listen: list[str], sizes: dict[str, float],
                       observe_every: int = 1) -> Microphone:
        mic = Microphone(self.model, materials, listen, sizes, seed=self.seed * 10 + len(self.mics),
                         start_time_s=float(self.data.time), observe_every=observe_every)
        self.mics.append(mic)
        return mic

    # --- stepping -----------------------------------------------------------------------------
    def command(self, target: mink.SE3) -> None:
        """Move the TCP to `target` within one control step: the joint targets ramp over its first
        `MOVE_FRACTION`, then hold (a discrete step as a real arm runs it: 1 mm takes ~30 ms, so contacts
        are struck at a few cm/s and ring, instead of being crept into)."""
        assert self.ik is not None, "place() first"
        q_new = self.ik.solve(target)
        q_old = self.q_cmd
        m, d = self.model, self.data
        ramp = max(1, round(MOVE_FRACTION * self.substeps))
        for k in range(1, self.substeps + 1):
            d.ctrl[self._act] = q_old + min(k / ramp, 1.0) * (q_new - q_old)
            mujoco.mj_step(m, d)
            for mic in self.mics:
                if k % mic.observe_every == 0:
                    mic.events.observe(d)
        self.q_cmd, self.target = q_new, target

    # --- sensors ------------------------------------------------------------------------------
    def render(self, camera: str) -> np.ndarray:
        return self.render_rgbd(camera)[0]

    def render_rgbd(self, camera: str) -> tuple[np.ndarray, np.ndarray]:
        """Colour and metric depth from one render pass (no sensor noise: the MULSA streams are clean)."""
        cam = self._cameras.get(camera)
        if cam is None:
            h, w = self.sensors.image_hw
            cam = self._cameras[camera] = RgbdCamera(self.model, camera, w, h)
        return cam.render(self.data)

    def intrinsics(self, camera: str) -> tuple[float, float, float, float]:
        """(fx, fy, cx, cy) in pixels of a rendered camera stream (square pixels, centred principal point)."""
        h, w = self.sensors.image_hw
        fy = h / 2 / math.tan(math.radians(float(self.model.camera(camera).fovy[0])) / 2)
        return fy, fy, w / 2, h / 2

    def _scale_force_n(self) -> float:
        return abs(float(self.data.sensordata[self._scale_sensor + 2]))

    def scale_grams(self, resolution_g: float = 0.1, noise_g: float = 0.05) -> float:
        """Load added on the scale since the episode started (tared at `place`), 0.1 g steps."""
        grams = (self._scale_force_n() - self._tare_n) / 9.81 * 1000.0 + self._scale_rng.normal(0.0, noise_g)
        return round(round(grams / resolution_g) * resolution_g, 6)

    def pad_frame(self) -> np.ndarray:
        """Left pad frame for the gap sensor: x along the finger (the sensor's 18.6 mm side), z into the object."""
        r = self.data.site_xmat[self._pad_site].reshape(3, 3)
        return np.stack([r[:, 1], -r[:, 0], r[:, 2]], axis=1)

    def pad_shear_mm(self, contact_area_mm2: float) -> np.ndarray:
        """Tangential load on the left pad → gel shear: u = F_t·t / (G·A) over the contact patch (mm)."""
        m, d = self.model, self.data
        frame = self.pad_frame()
        total = np.zeros(3)
        for i in range(d.ncon):
            c = d.contact[i]
            if self._pad_geom not in (c.geom1, c.geom2):
                continue
            mujoco.mj_contactForce(m, d, i, self._force6)
            world = c.frame.reshape(3, 3).T @ self._force6[:3]
            total += world if c.geom2 == self._pad_geom else -world  # force on the pad
        local = frame.T @ total
        if contact_area_mm2 <= 0.0:
            return np.zeros(2, np.float32)
        shear = local[:2] * GEL_THICKNESS_MM / (GEL_SHEAR_MODULUS_MPA * contact_area_mm2)
        return np.clip(shear, -1.5, 1.5).astype(np.float32)  # beyond ~1.5 mm the gel slips instead

    def tactile(self, shore00: float) -> tuple[np.ndarray, np.ndarray]:
        frame = self.pad_frame()
        gap = self.gap.gap_mm(self.data, self.data.site_xpos[self._pad_site], frame)
        cfg = self.gelsight.config
        area = float(np.count_nonzero(gap < 0.0)) * cfg.sensing_mm[0] * cfg.sensing_mm[1] / gap.size
        shear = self.pad_shear_mm(area)
        image = self.gelsight.press(gap, shore00, shear_mm=(float(shear[0]), float(shear[1]))).image
        return image, shear

    def tcp_pose6(self) -> np.ndarray:
        return pose6(self.data.site_xpos[self._tcp], self.data.site_xmat[self._tcp].reshape(3, 3))

    def tcp_pose(self) -> mink.SE3:
        """Measured TCP pose (world = arm base frame)."""
        rotation = mink.SO3.from_matrix(self.data.site_xmat[self._tcp].reshape(3, 3).copy())
        return mink.SE3.from_rotation_and_translation(rotation, self.data.site_xpos[self._tcp].copy())

    def torques(self) -> np.ndarray:
        return self.data.qfrc_actuator[self._dadr].astype(np.float32)

    def joint_state(self) -> tuple[list[str], np.ndarray, np.ndarray]:
        """Arm joint names (unprefixed), positions (rad) and velocities (rad/s)."""
        return self.info.joint_names(), self.data.qpos[self._qadr].copy(), self.data.qvel[self._dadr].copy()

    def gripper_width_m(self) -> float:
        return float(sum(self.data.qpos[adr] for adr in self._fingers))

    def held_wrench(self) -> tuple[np.ndarray, np.ndarray]:
        """Force (N) and torque about the TCP (N·m) that everything but the fingers exerts on the held
        object, in the TCP frame: what a tared wrist force-torque sensor would read of the contacts (the
        changing weight of a pour's bed is not in it; the joint torques carry that)."""
        m, d = self.model, self.data
        arm_bodies = self._arm_bodies
        origin, rotation = d.site_xpos[self._tcp], d.site_xmat[self._tcp].reshape(3, 3)
        force, torque = np.zeros(3), np.zeros(3)
        for i in range(d.ncon):
            c = d.contact[i]
            b1, b2 = int(m.geom_bodyid[c.geom1]), int(m.geom_bodyid[c.geom2])
            if self.held not in (b1, b2) or b1 in arm_bodies or b2 in arm_bodies:
                continue
            mujoco.mj_contactForce(m, d, i, self._force6)
            on_held = c.frame.reshape(3, 3).T @ self._force6[:3]  # acts on geom2
            if b1 == self.held:
                on_held = -on_held
            force += on_held
            torque += np.cross(c.pos - origin, on_held)
        return rotation.T @ force, rotation.T @ torque

    def observe(self, shore00: float) -> Observation:
        audio = np.stack([mic.read(self.dt) for mic in self.mics]).astype(np.float32)
        tactile, shear = self.tactile(shore00)
        table, table_depth = self.render_rgbd(CAMERA_NAME)
        wrist, wrist_depth = self.render_rgbd(WRIST_CAMERA)
        return Observation(table=table, wrist=wrist, tactile=tactile, audio=audio, scale_g=self.scale_grams(),
                           torques=self.torques(), pose=self.tcp_pose6(), shear_mm=shear,
                           depth={CAMERA_NAME: table_depth, WRIST_CAMERA: wrist_depth})

    def close(self) -> None:
        for cam in self._cameras.values():
            cam.close()
        self._cameras.clear()


def tool_down_pose(position: np.ndarray, yaw: float = 0.0, tilt_about_y: float = 0.0) -> mink.SE3:
    """TCP pose pointing down, fingers closing along world y (yaw 0), optionally tilted about world y."""
    c, s = math.cos(yaw), math.sin(yaw)
    down = np.array([[c, s, 0.0], [s, -c, 0.0], [0.0, 0.0, -1.0]])
    rotation = Rotation.from_rotvec([0.0, tilt_about_y, 0.0]).as_matrix() @ down
    return mink.SE3.from_rotation_and_translation(mink.SO3.from_matrix(rotation), np.asarray(position, float))


def side_grasp_pose(position: np.ndarray, tilt_about_y: float = 0.0) -> mink.SE3:
    """TCP pose approaching along world +y with the fingers closing along world x (a cup held from its
    side, as for pouring), optionally turned about the approach axis (world y)."""
    rotation = Rotation.from_rotvec([0.0, tilt_about_y, 0.0]).as_matrix() @ SIDE_GRASP
    return mink.SE3.from_rotation_and_translation(mink.SO3.from_matrix(rotation), np.asarray(position, float))

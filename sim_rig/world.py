"""The rig's MuJoCo world: table, fixed RGB-D camera, lights, objects (and the arm, when attached).

`build_spec(scene)` makes the `MjSpec`; `World` owns model and data, steps physics, renders RGB-D and
reports privileged truth (object poses, labels, hardness) for evaluation and tests only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from sim_rig.camera import GLContexts, RgbdCamera
from sim_rig.devices import ARM_PREFIX, GEL_PAD_GEOM, ArmDevice, AudioDevice, TactileDevice
from sim_rig.objects.builder import add_object
from sim_rig.robots import load_spec
from sim_rig.scene import CameraSpec, ScaleSpec, Scene
from sim_rig.tactile.config import SETUPS

TABLE_HEIGHT_M = 0.75
TABLE_HALF = (0.55, 0.60, 0.02)  # x, y, thickness (half sizes)
TABLE_CENTRE = (-0.05, -0.30)
CAMERA_NAME = "table_cam"
# RealSense D435 colour stream: fy ≈ 615 px at 640×480 and ≈ 922 px at 1280×720 (≈ 42.6° vertical).
D435_FY = {"640x480": 615.0, "1280x720": 922.0}
PHYSICS_DT_S = 0.001
NOISE_BANK = 4  # depth-noise frames drawn once per world


def _look_at(position: np.ndarray, target: np.ndarray) -> list[float]:
    """MuJoCo `xyaxes` for a camera at `position` looking at `target` (it looks along its −z)."""
    forward = target - position
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    return [*right.tolist(), *up.tolist()]


def camera_fovy_deg(camera: CameraSpec) -> float:
    return math.degrees(2 * math.atan(camera.size[1] / 2 / D435_FY[camera.resolution]))


def build_spec(scene: Scene) -> mujoco.MjSpec:
    scene = scene.resolve()
    spec = mujoco.MjSpec()
    spec.modelname = scene.name
    spec.option.timestep = PHYSICS_DT_S
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    # Offscreen speed (DESIGN §7): no shadows, no MSAA; buffers big enough for 1280×720.
    spec.visual.quality.shadowsize = 0
    spec.visual.quality.offsamples = 0
    spec.visual.global_.offwidth, spec.visual.global_.offheight = 1280, 720
    spec.visual.headlight.ambient = [0.35, 0.35, 0.35]

    world = spec.worldbody
    world.add_light(name="key", pos=[0.3, -0.2, 1.6], dir=[-0.3, -0.2, -1], diffuse=[0.7, 0.7, 0.7],
                    castshadow=False)
    world.add_light(name="fill", pos=[-0.8, -1.0, 1.2], dir=[0.6, 0.6, -1], diffuse=[0.3, 0.3, 0.3],
                    castshadow=False)
    spec.add_texture(name="wood", type=mujoco.mjtTexture.mjTEXTURE_2D, builtin=mujoco.mjtBuiltin.mjBUILTIN_FLAT,
                     width=256, height=256, rgb1=[0.62, 0.52, 0.40], rgb2=[0.62, 0.52, 0.40],
                     mark=mujoco.mjtMark.mjMARK_RANDOM, random=0.05, markrgb=[0.55, 0.45, 0.34])
    table_mat = spec.add_material(name="table_mat", texrepeat=[4, 4])
    table_mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "wood"
    world.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[3, 3, 0.1],
                   pos=[0, 0, -TABLE_HEIGHT_M], rgba=[0.3, 0.3, 0.32, 1])
    world.add_geom(name="table", type=mujoco.mjtGeom.mjGEOM_BOX, size=list(TABLE_HALF),
                   pos=[TABLE_CENTRE[0], TABLE_CENTRE[1], -TABLE_HALF[2]], material="table_mat")
    cam = scene.camera
    world.add_camera(name=CAMERA_NAME, pos=list(cam.position),
                     xyaxes=_look_at(np.array(cam.position, float), np.array(cam.target, float)),
                     fovy=camera_fovy_deg(cam))
    if scene.scale is not None:
        _add_scale(spec, scene.scale)
    if scene.arm is not None:
        _add_arm(spec, scene.arm, scene.arm_tool)
    for obj in scene.objects:
        add_object(spec, obj)
    if scene.arm == "ufactory_850" and scene.arm_tool == "gelsight":
        fixed = ["table", "scale_platform"] if scene.scale is not None else ["table"]
        _add_pad_pairs(spec, [obj.name for obj in scene.objects], fixed)
    return spec


# A geom whose surface moved less than this (m) since the last render looks the same to the table camera: a
# pixel spans ~1 mm there (640×480, fx 615, 0.6 m away) and depth noise is ~1.4 mm, so 0.1 mm shifts an edge
# by a tenth of a pixel. The camera reuses that render. Fruit rocking after a scene loads, the pad pressing
# one, the arm settling all render again; an arm holding still, to within its servo's drift, does not.
STILL_SURFACE_TOL_M = 1e-4
SCALE_HALF_HEIGHT_M = 0.008
# Gel pad contact. The tactile image is made from the pad's overlap with what it presses, so each
# 0.25 mm probe step must become ~0.25 mm more overlap (as in the hardness datasets' gap maps) at the few
# newtons a GelSight press takes: the contact must be much softer than the arm's ~13 N/mm. MuJoCo's soft
# contact is in acceleration units, so one time constant would make a 20 g strawberry push back ten times
# less than a 400 g mango. The pad therefore collides only through explicit pairs, one per object geom
# (time constant from the object's mass: about 1 N/mm whatever it weighs) and one with the table.
PAD_TIMECONST_REF = (0.15, 0.35)  # (s, kg): measured 2.4 N at 3.3 mm on a 350 g mango
PAD_TABLE_TIMECONST_S = 0.03
PAD_MIN_TIMECONST_S = 0.004  # ≥ 2 physics steps, or the contact is unstable


def pad_timeconst(mass_kg: float) -> float:
    """The pad pair's time constant for a free object of this mass (stiffness ∝ mass / timeconst²)."""
    timeconst, reference_kg = PAD_TIMECONST_REF
    return max(PAD_MIN_TIMECONST_S, timeconst * math.sqrt(mass_kg / reference_kg))


def _add_pad_pairs(spec: mujoco.MjSpec, objects: list[str], fixed: list[str]) -> None:
    """One pair per object and per fixed geom the pad can reach (the table, a scale's platform): the
    GelSight's no-contact shortcut (`TactileDevice.pad_in_contact`) relies on the list being complete."""
    pad = spec.geom(ARM_PREFIX + GEL_PAD_GEOM)
    pad.contype, pad.conaffinity = 0, 0  # no dynamic contacts: the pairs below are the pad's only ones
    slide, spin, roll = pad.friction  # the gel class's own friction and impedance (the robot's XML)
    for name, other in [*((g, g) for g in fixed), *((o, f"{o}_geom") for o in objects)]:
        spec.add_pair(name=f"pad_{name}", geomname1=pad.name, geomname2=other, condim=pad.condim,
                      friction=[slide, slide, spin, roll, roll], solimp=list(pad.solimp),
                      solref=[PAD_TABLE_TIMECONST_S, 1.0])


def _tune_pad_pairs(model: mujoco.MjModel) -> None:
    """Set each object pair's time constant from the mass the compiled model gives the object."""
    for i in range(model.npair):
        name = model.pair(i).name.removeprefix("pad_")  # the compiler may swap a pair's geoms: go by name
        if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name) >= 0:  # an object (fixed geoms keep theirs)
            model.pair_solref[i] = [pad_timeconst(float(model.body(name).mass[0])), 1.0]


def _add_arm(spec: mujoco.MjSpec, name: str, tool: str) -> None:
    frame = spec.worldbody.add_frame(pos=[0.0, 0.0, 0.0])
    arm = load_spec(name, "charuco" if tool == "charuco" and name == "ufactory_850" else None)
    arm.compile()  # settles an edited spec's keyframes, so attaching namespaces them correctly
    spec.attach(arm, prefix=ARM_PREFIX, frame=frame)


def _add_scale(spec: mujoco.MjSpec, scale: ScaleSpec) -> None:
    """A platform welded to the world (no joint): MuJoCo's `force` sensor at its site then reads the
    support force the table gives it, i.e. the platform's weight plus whatever rests on it."""
    body = spec.worldbody.add_body(name="scale", pos=[scale.x, scale.y, SCALE_HALF_HEIGHT_M])
    body.add_geom(name="scale_platform", type=mujoco.mjtGeom.mjGEOM_BOX,
                  size=[scale.half_size_m, scale.half_size_m, SCALE_HALF_HEIGHT_M], rgba=[0.85, 0.85, 0.88, 1],
                  mass=0.3)
    body.add_site(name="scale_site", pos=[0, 0, -SCALE_HALF_HEIGHT_M])
    spec.add_sensor(name="scale_force", type=mujoco.mjtSensor.mjSENS_FORCE, objtype=mujoco.mjtObj.mjOBJ_SITE,
                    objname="scale_site")


def _has_key(model: mujoco.MjModel, name: str) -> bool:
    return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, name) >= 0


@dataclass(frozen=True)
class ObjectTruth:
    name: str
    kind: str
    ripeness: str | None
    shore00: float
    position: tuple[float, float, float]
    quat: tuple[float, float, float, float]


class World:
    """Model + data of one scene. Not thread-safe: one owner steps, renders and reads it."""

    def __init__(self, scene: Scene, gl: GLContexts | None = None) -> None:
        """`gl`: the GL contexts to render in (see `sim_rig.camera`); None: the camera opens its own."""
        self.scene = scene.resolve()
        self._gl = gl
        self.spec = build_spec(self.scene)
        self.model = self.spec.compile()
        _tune_pad_pairs(self.model)
        self.data = mujoco.MjData(self.model)
        self.arm: ArmDevice | None = None
        self.tactile: TactileDevice | None = None
        self.audio: AudioDevice | None = None
        if self.scene.arm is not None:
            home = self.model.key(ARM_PREFIX + "home") if _has_key(self.model, ARM_PREFIX + "home") else None
            if home is not None:
                mujoco.mj_resetDataKeyframe(self.model, self.data, home.id)
            mujoco.mj_forward(self.model, self.data)
            self.arm = ArmDevice(self.model, self.data, self.scene.arm)
            if self.scene.arm == "ufactory_850" and self.scene.arm_tool == "gelsight":
                hardness = {o.name: float(o.shore00) for o in self.scene.objects}
                self.tactile = TactileDevice(self.model, self.data, hardness, SETUPS[self.scene.gelsight_setup](),
                                             seed=self.scene.seed)
                if self.scene.contact_mic:
                    self.audio = AudioDevice(self.model, hardness, seed=self.scene.seed)
        mujoco.mj_forward(self.model, self.data)
        self._camera: RgbdCamera | None = None
        self._last_render: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None = None  # rgb, depth, poses
        self._rng = np.random.default_rng(self.scene.seed)
        self._noise_bank: np.ndarray | None = None

    @property
    def time(self) -> float:
        return float(self.data.time)

    def step(self, seconds: float) -> None:
        """Advance physics; with an arm, in control ticks (controller update, then its physics steps)."""
        if self.arm is None:
            for _ in range(max(1, round(seconds / self.model.opt.timestep))):
                mujoco.mj_step(self.model, self.data)
            return
        controller = self.arm.controller
        for _ in range(max(1, round(seconds / controller.control_dt))):
            controller.step()
            for _ in range(controller.substeps):
                mujoco.mj_step(self.model, self.data)
                if self.audio is not None:
                    self.audio.observe(self.data)  # contact speeds right after the step, as impacts need

    def settle(self, seconds: float = 0.5) -> None:
        """Let objects come to rest on the table."""
        self.step(seconds)

    # --- camera --------------------------------------------------------------------------------
    def render_rgbd(self, noise: bool = True, reuse: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """Colour (H×W×3 uint8) and metric depth along the optical axis (H×W float32, 0 = no reading).

        With `reuse`, a scene whose geoms have not moved since the last render (`STILL_SURFACE_TOL_M`) is
        not rendered again: the same picture, with fresh depth noise. Settled objects and an arm at rest
        are most of what the rig's camera sees, and a render is ~10 ms of its CPU."""
        rgb, depth = self._clean_render(reuse)
        return rgb.copy(), self._depth_noise(depth) if noise else depth.copy()

    def still_depth_frames(self, n: int) -> list[np.ndarray]:
        """`n` consecutive noisy depth frames of a scene that does not move: one render, `n` noise draws
        (what `render_rgbd` gives `n` times over)."""
        _, depth = self._clean_render(reuse=True)
        return [self._depth_noise(depth) for _ in range(n)]

    def _clean_render(self, reuse: bool) -> tuple[np.ndarray, np.ndarray]:
        if self._camera is None:
            width, height = self.scene.camera.size
            self._camera = RgbdCamera(self.model, CAMERA_NAME, width, height, self._gl)
        last = self._last_render
        if not (reuse and last is not None and self._surface_moved_m(last[2], last[3]) <= STILL_SURFACE_TOL_M):
            rgb, depth = self._camera.render(self.data)
            last = self._last_render = (rgb, depth, self.data.geom_xpos.copy(), self.data.geom_xmat.copy())
        return last[0], last[1]

    def _surface_moved_m(self, xpos: np.ndarray, xmat: np.ndarray) -> float:
        """An upper bound on how far any geom's surface has moved since it stood at `xpos`, `xmat`: its centre's
        shift plus its rotation's change (Frobenius norm, ≥ the largest a point can turn) times its bounding
        radius (0 for a plane: the table, which stays put)."""
        shift = np.linalg.norm(self.data.geom_xpos - xpos, axis=1)
        turn = np.linalg.norm(self.data.geom_xmat - xmat, axis=1)
        return float((shift + turn * self.model.geom_rbound).max())

    def _depth_noise(self, depth: np.ndarray) -> np.ndarray:
        """RealSense-like: σ_z ∝ z², and holes where depth jumps (object edges).

        Noise comes from a bank drawn once and shifted at random per frame: drawing 300 k fresh normals
        per frame would cost more than rendering it.
        """
        if self._noise_bank is None or self._noise_bank.shape[1:] != depth.shape:
            self._noise_bank = self._rng.standard_normal((NOISE_BANK, *depth.shape), dtype=np.float32)
        i, dy, dx = self._rng.integers((NOISE_BANK, *depth.shape))
        unit = np.roll(self._noise_bank[i], (dy, dx), axis=(0, 1))
        noisy = depth + unit * (self.scene.camera.depth_noise_at_1m_m * depth * depth)
        jump = np.zeros(depth.shape, dtype=bool)
        jump[:, 1:] |= np.abs(np.diff(depth, axis=1)) > 0.02
        jump[1:, :] |= np.abs(np.diff(depth, axis=0)) > 0.02
        noisy[jump & (unit > -0.5)] = 0.0  # ~70 % of edge pixels drop out, as on the sensor
        return noisy.astype(np.float32, copy=False)

    def scale_grams(self) -> float:
        """The scale's reading: load on the platform in grams, tared, noisy and quantised like a real one."""
        spec = self.scene.scale
        if spec is None:
            raise LookupError("this scene has no scale")
        sensor = self.model.sensor("scale_force")
        force = self.data.sensordata[sensor.adr[0]: sensor.adr[0] + 3]
        platform = self.model.body("scale")
        tare = float(self.model.body_subtreemass[platform.id]) * -self.model.opt.gravity[2]
        # The sensor reports the force on the platform in the site frame; its weight pulls along −z.
        grams = (abs(float(force[2])) - tare) / 9.81 * 1000.0
        grams += float(self._rng.normal(0.0, spec.noise_g))
        return round(round(grams / spec.resolution_g) * spec.resolution_g, 6)

    def camera_truth(self) -> np.ndarray:
        """base_T_camera (4×4, OpenCV camera axes: x right, y down, z forward). Privileged."""
        cam = self.model.camera(CAMERA_NAME)
        transform = np.eye(4)
        # MuJoCo cameras look along −z with y up; OpenCV's look along +z with y down.
        transform[:3, :3] = self.data.cam_xmat[cam.id].reshape(3, 3) @ np.diag([1.0, -1.0, -1.0])
        transform[:3, 3] = self.data.cam_xpos[cam.id]
        return transform

    def intrinsics(self) -> tuple[float, float, float, float]:
        """(fx, fy, cx, cy) of the table camera in pixels."""
        return intrinsics_of(self.scene)

    # --- privileged truth ----------------------------------------------------------------------
    def truth(self) -> list[ObjectTruth]:
        out = []
        for obj in self.scene.objects:
            body = self.model.body(obj.name)
            out.append(ObjectTruth(obj.name, obj.kind, obj.ripeness, float(obj.shore00),
                                   tuple(self.data.xpos[body.id].tolist()), tuple(self.data.xquat[body.id].tolist())))
        return out

    def close(self) -> None:
        if self._camera is not None:
            self._camera.close()
            self._camera = None


def intrinsics_of(scene: Scene) -> tuple[float, float, float, float]:
    """(fx, fy, cx, cy) in pixels of `scene`'s table camera."""
    width, height = scene.camera.size
    fy = D435_FY[scene.camera.resolution]
    return fy, fy, width / 2, height / 2

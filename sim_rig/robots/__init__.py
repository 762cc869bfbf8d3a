"""Arm models of the rig and what a controller or scene builder needs to know about each.

`ROBOTS` maps a name to a `RobotInfo`; `load_spec(name)` gives a fresh `MjSpec` of the arm (base at the
origin, x forward, z up) that a scene builder attaches to a table frame:

    frame = scene.worldbody.add_frame(pos=[0, 0, 0])
    scene.attach(load_spec("ufactory_850"), prefix="arm/", frame=frame)

`spec.attach` prefixes every name of the child (joints, actuators, sites, bodies, the `home` key): pass
the same prefix to `RobotInfo.joint_names(prefix)` etc. or to `CartesianController(prefix=...)`, and
set the arm's start pose from `RobotInfo.home`. Give the scene the arm's options first (timestep 1 ms,
`implicitfast`); MuJoCo 4.0 keeps the parent's and warns about the conflict otherwise.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import mujoco
import numpy as np

HERE = Path(__file__).parent

Tool = Literal["gelsight", "charuco"]


@dataclass(frozen=True)
class Workspace:
    """Where targets may lie, in the robot base frame (m): an axis-aligned box, less what lies beyond the
    arm's reach or inside its own base column (horizontal distance from the base z axis).

    It is a safety envelope, not a guarantee: a target inside may still be unreachable in the asked
    orientation (the controller then raises UnreachableError). z >= 0 keeps the tool above the table top.
    """

    lo: tuple[float, float, float]
    hi: tuple[float, float, float]
    max_radius: float
    min_radius: float

    def contains(self, position: np.ndarray) -> bool:
        p = np.asarray(position, dtype=float)
        in_box = bool(np.all(p >= np.asarray(self.lo)) and np.all(p <= np.asarray(self.hi)))
        return in_box and self.min_radius <= float(np.hypot(p[0], p[1])) <= self.max_radius


@dataclass(frozen=True)
class MotionLimits:
    """Cartesian limits of one straight-line move of the tool site."""

    linear_speed: float  # m/s
    linear_accel: float  # m/s²
    angular_speed: float  # rad/s
    angular_accel: float  # rad/s²

    def clipped(self, cap: MotionLimits) -> MotionLimits:
        return MotionLimits(min(self.linear_speed, cap.linear_speed), min(self.linear_accel, cap.linear_accel),
                            min(self.angular_speed, cap.angular_speed), min(self.angular_accel, cap.angular_accel))


@dataclass(frozen=True)
class RobotInfo:
    name: str
    xml: Path
    base_body: str
    joints: tuple[str, ...]  # the arm's joints, base to flange
    actuators: tuple[str, ...]  # position actuators, one per joint, same order
    tcp_site: str
    home: tuple[float, ...]  # arm joint positions (rad)
    joint_speed: tuple[float, ...]  # vendor joint speed limits (rad/s)
    joint_accel: tuple[float, ...]  # vendor joint acceleration limits (rad/s²)
    workspace: Workspace
    motion: MotionLimits  # default working limits of a move
    motion_max: MotionLimits  # the vendor's Cartesian maxima; requests are clipped to these
    tool_sites: tuple[str, ...] = ()
    gripper_actuator: str | None = None  # opening width in metres

    @property
    def dof(self) -> int:
        return len(self.joints)

    def joint_names(self, prefix: str = "") -> list[str]:
        return [prefix + n for n in self.joints]

    def actuator_names(self, prefix: str = "") -> list[str]:
        return [prefix + n for n in self.actuators]

    def site_name(self, site: str | None = None, prefix: str = "") -> str:
        return prefix + (site or self.tcp_site)


ROBOTS: dict[str, RobotInfo] = {
    "ufactory_850": RobotInfo(
        name="ufactory_850",
        xml=HERE / "ufactory_850" / "ufactory_850.xml",
        base_body="link_base",
        joints=tuple(f"joint{i}" for i in range(1, 7)),
        actuators=tuple(f"actuator{i}" for i in range(1, 7)),
        tcp_site="tcp",
        # GelSight pad 0.35 m in front, 0.30 m above the base, pressing straight down.
        home=(0.0, -0.0585, -0.5302, 0.0, -0.4717, 0.0),
        joint_speed=(3.14,) * 6,  # 180 deg/s on every joint (uFactory 850 spec sheet)
        joint_accel=(20.0,) * 6,  # the xArm SDK's cap on joint acceleration (its default is 8.7)
        workspace=Workspace(lo=(-0.80, -0.80, 0.0), hi=(0.80, 0.80, 0.80), max_radius=0.80, min_radius=0.12),
        # A brisk working speed: the xArm SDK defaults to 0.1 m/s and 2 m/s², its cap is 1 m/s.
        motion=MotionLimits(linear_speed=0.25, linear_accel=1.0, angular_speed=1.0, angular_accel=3.0),
        # uFactory 850: max TCP speed 1 m/s; the SDK caps TCP acceleration at 50 m/s². Rotation is bounded
        # by the joints (3.14 rad/s, 20 rad/s²).
        motion_max=MotionLimits(linear_speed=1.0, linear_accel=50.0, angular_speed=3.14, angular_accel=20.0),
        tool_sites=("gelsight",),
    ),
    "franka_panda": RobotInfo(
        name="franka_panda",
        xml=HERE / "franka_panda" / "panda.xml",
        base_body="link0",
        joints=tuple(f"joint{i}" for i in range(1, 8)),
        actuators=tuple(f"actuator{i}" for i in range(1, 8)),
        tcp_site="tcp",
        home=(0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398),  # Franka's "ready" pose
        joint_speed=(2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61),  # Franka datasheet
        joint_accel=(15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0),  # Franka datasheet
        workspace=Workspace(lo=(-0.75, -0.75, 0.0), hi=(0.75, 0.75, 0.80), max_radius=0.78, min_radius=0.15),
        motion=MotionLimits(linear_speed=0.25, linear_accel=1.0, angular_speed=1.0, angular_accel=3.0),  # working speed
        # libfranka Cartesian limits: 1.7 m/s, 13 m/s², 2.5 rad/s, 25 rad/s².
        motion_max=MotionLimits(linear_speed=1.7, linear_accel=13.0, angular_speed=2.5, angular_accel=25.0),
        tool_sites=("left_pad", "right_pad"),
        gripper_actuator="gripper",
    ),
}


def robot(name: str) -> RobotInfo:
    try:
        return ROBOTS[name]
    except KeyError:
        raise KeyError(f"unknown robot {name!r}; known: {sorted(ROBOTS)}") from None


def load_spec(name: str, tool: Tool | None = None) -> mujoco.MjSpec:
    """A fresh spec of the arm. `tool="charuco"` swaps the uFactory's GelSight for the calibration board."""
    info = robot(name)
    spec = mujoco.MjSpec.from_file(str(info.xml))
    if tool in (None, "gelsight"):
        if tool == "gelsight" and name != "ufactory_850":
            raise ValueError(f"{name} carries its pads on the gripper; no gelsight tool to mount")
        return spec
    if tool != "charuco" or name != "ufactory_850":
        raise ValueError(f"tool {tool!r} is not offered on {name}")
    spec.delete(spec.body("gelsight"))
    board = mujoco.MjSpec.from_file(str(HERE / "ufactory_850" / "charuco_board.xml"))
    # attach() wants a non-empty prefix; strip it again from bodies and sites so the tool's names
    # (`charuco_board`, `tcp`) read the same as the GelSight tool's.
    spec.attach(board, site=spec.site("flange"), prefix="charuco/")
    for element in [*spec.bodies, *spec.sites]:
        if element.name.startswith("charuco/"):
            element.name = element.name.removeprefix("charuco/")
    return spec


def kinematic_model(name: str, tool: Tool | None = None) -> mujoco.MjModel:
    """The arm alone for inverse kinematics: gripper joints welded, so qpos holds just the arm joints."""
    info = robot(name)
    spec = load_spec(name, tool)
    arm = set(info.joints)
    for actuator in list(spec.actuators):
        spec.delete(actuator)
    for equality in list(spec.equalities):
        spec.delete(equality)
    for tendon in list(spec.tendons):
        spec.delete(tendon)
    for key in list(spec.keys):
        spec.delete(key)
    for joint in list(spec.joints):
        if joint.name not in arm:
            spec.delete(joint)
    model = spec.compile()
    assert model.nq == model.nv == info.dof, f"{name}: kinematic model has nq={model.nq}"
    return model

"""Straight-line Cartesian moves of an arm's tool site, on mink differential inverse kinematics.

A move is a straight line in position and a geodesic in orientation, both timed by one trapezoidal
profile that respects the linear and angular speed and acceleration limits. Every control tick the
profile gives a reference pose, one mink step (FrameTask on the site, PostureTask, ConfigurationLimit,
VelocityLimit) moves the commanded joint configuration towards it, and that configuration is written
to the position actuators. Between moves the controller keeps writing the last command, so the arm
holds still.

The controller keeps its own kinematic model of the arm (`kinematic_model`): the QP holds the arm's
joints only, whatever else the scene simulates. Targets are in the robot base frame unless
`frame="world"` is given.

    ctrl = CartesianController(model, data, "ufactory_850", prefix="arm/")
    ctrl.move_to(tool_down([0.4, -0.3, 0.05]))
    while not ctrl.done:
        ctrl.step()
        for _ in range(ctrl.substeps):
            mujoco.mj_step(model, data)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from ctypes import c_int
from dataclasses import dataclass
from typing import Literal

import daqp
import mink
import mujoco
import numpy as np

from sim_rig.control.errors import UnreachableError, WorkspaceError
from sim_rig.robots import MotionLimits, RobotInfo, Tool, kinematic_model, robot

PoseLike = mink.SE3 | Sequence[float] | np.ndarray
# How far the IK may fall behind the moving reference before the line counts as unfollowable.
TRACK_TOL_M = 5e-3
TRACK_TOL_RAD = 0.05


class TrapezoidProfile:
    """Path parameter s(t) in [0, 1] with |ds/dt| <= speed and |d²s/dt²| <= accel, at rest at both ends."""

    def __init__(self, speed: float, accel: float) -> None:
        if speed <= 0 or accel <= 0:
            raise ValueError("speed and acceleration must be positive")
        if speed * speed / accel >= 1.0:  # never reaches cruise speed: triangular profile
            self.t_accel = math.sqrt(1.0 / accel)
            self.speed = accel * self.t_accel
            self.t_cruise = 0.0
        else:
            self.t_accel = speed / accel
            self.speed = speed
            self.t_cruise = (1.0 - speed * self.t_accel) / speed
        self.accel = accel
        self.duration = 2 * self.t_accel + self.t_cruise

    def __call__(self, t: float) -> float:
        if t <= 0.0:
            return 0.0
        if t >= self.duration:
            return 1.0
        if t < self.t_accel:
            return 0.5 * self.accel * t * t
        s_accel = 0.5 * self.accel * self.t_accel**2
        if t < self.t_accel + self.t_cruise:
            return s_accel + self.speed * (t - self.t_accel)
        remaining = self.duration - t
        return 1.0 - 0.5 * self.accel * remaining * remaining


def tool_down(position: Sequence[float] | np.ndarray, yaw: float | None = None) -> mink.SE3:
    """Pose with the site's +z (the GelSight press direction) pointing straight down.

    `yaw` turns the site's x axis about the vertical; by default it points away from the base axis,
    which is how the arm arrives there without winding its wrist.
    """
    p = np.asarray(position, dtype=float)
    if yaw is None:
        yaw = math.atan2(p[1], p[0]) if math.hypot(p[0], p[1]) > 1e-6 else 0.0
    c, s = math.cos(yaw), math.sin(yaw)
    rotation = np.array([[c, s, 0.0], [s, -c, 0.0], [0.0, 0.0, -1.0]])  # columns: x, y, z = down
    return mink.SE3.from_rotation_and_translation(mink.SO3.from_matrix(rotation), p)


@dataclass(frozen=True)
class _Line:
    """One planned move: straight in position, geodesic in orientation, timed by `profile`."""

    start: mink.SE3
    goal: mink.SE3
    twist: np.ndarray  # rotation from start to goal, as an axis-angle vector in the start frame
    profile: TrapezoidProfile | None  # None: start and goal coincide

    @property
    def duration(self) -> float:
        return self.profile.duration if self.profile else 0.0

    def pose(self, s: float) -> mink.SE3:
        position = (1 - s) * self.start.translation() + s * self.goal.translation()
        rotation = self.start.rotation() @ mink.SO3.exp(s * self.twist)
        return mink.SE3.from_rotation_and_translation(rotation, position)


@dataclass(frozen=True)
class _JointLine:
    """A move straight through joint space (to home, or out of a wound-up configuration)."""

    q_start: np.ndarray
    q_goal: np.ndarray
    goal: mink.SE3  # where the site ends up, for site_error()
    profile: TrapezoidProfile | None

    @property
    def duration(self) -> float:
        return self.profile.duration if self.profile else 0.0

    def q(self, s: float) -> np.ndarray:
        return self.q_start + s * (self.q_goal - self.q_start)


class CartesianController:
    """Moves one arm's tool site along straight lines; call `step()` once per control tick."""

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        robot_name: str = "ufactory_850",
        *,
        prefix: str = "",
        site: str | None = None,
        tool: Tool | None = None,
        limits: MotionLimits | None = None,
        control_dt: float = 0.004,
        position_tol: float = 1e-4,
        orientation_tol: float = 1e-3,
        settle_tol: float = 2e-4,
        settle_timeout: float = 1.5,
        solver: str = "daqp",
    ) -> None:
        self.info: RobotInfo = robot(robot_name)
        self.model, self.data, self.prefix = model, data, prefix
        self.site = site or self.info.tcp_site
        self.limits = (limits or self.info.motion).clipped(self.info.motion_max)
        self.control_dt = control_dt
        self.substeps = max(1, round(control_dt / model.opt.timestep))
        self.position_tol, self.orientation_tol = position_tol, orientation_tol
        self.settle_tol, self.settle_timeout = settle_tol, settle_timeout
        self.solver = solver

        sim_joints = [model.joint(n) for n in self.info.joint_names(prefix)]
        self._qpos_adr = np.array([j.qposadr[0] for j in sim_joints])
        self._dof_adr = np.array([j.dofadr[0] for j in sim_joints])
        self._act_ids = np.array([model.actuator(n).id for n in self.info.actuator_names(prefix)])
        self._base_id = model.body(prefix + self.info.base_body).id
        model.site(prefix + self.site)  # fail now, with MuJoCo's message, if the site is missing

        ik_model = kinematic_model(self.info.name, tool)
        self._config = mink.Configuration(ik_model, self.measured_q())
        self._probe = mink.Configuration(ik_model, self.measured_q())  # planning and measuring scratch
        ik_model.site(self.site)  # the mounted tool must carry the site
        self._frame = mink.FrameTask(self.site, "site", position_cost=1.0, orientation_cost=1.0, lm_damping=1e-3)
        # Costs enter squared: 1e-2 on the posture is 1e-4 of the frame task, enough to keep a redundant
        # arm near home and a 6-DOF arm away from drifting at singularities.
        self._posture = mink.PostureTask(ik_model, cost=1e-2)
        self._home = np.array(self.info.home)
        self._ik_limits = [
            mink.ConfigurationLimit(ik_model),
            mink.VelocityLimit(ik_model, dict(zip(self.info.joints, 0.95 * np.array(self.info.joint_speed),
                                                  strict=True))),
        ]

        self._line: _Line | _JointLine | None = None
        self._t = 0.0
        self._converged = False
        self._t_converged = 0.0
        self._settled = False
        self._done = True
        self._error: UnreachableError | None = None
        self._write_ctrl()

    # --- state ---------------------------------------------------------------------------------
    @property
    def done(self) -> bool:
        """The last move is over: reached and settled, given up (see `error`), or stopped."""
        return self._done

    @property
    def settled(self) -> bool:
        """The last move ended with the measured site within `settle_tol` of the target and at rest."""
        return self._settled

    @property
    def error(self) -> UnreachableError | None:
        """Why the last move was abandoned, or None."""
        return self._error

    @property
    def commanded_q(self) -> np.ndarray:
        return self._config.q.copy()

    @property
    def target(self) -> mink.SE3 | None:
        """Goal of the current or last move, in the base frame."""
        return self._line.goal if self._line else None

    def measured_q(self) -> np.ndarray:
        return self.data.qpos[self._qpos_adr].copy()

    def base_pose(self) -> mink.SE3:
        """World pose of the robot base (where the scene attached the arm)."""
        rotation = mink.SO3(wxyz=self.data.xquat[self._base_id].copy())
        return mink.SE3.from_rotation_and_translation(rotation, self.data.xpos[self._base_id].copy())

    def site_pose(self, measured: bool = True) -> mink.SE3:
        """Base-frame pose of the controlled site: of the simulated arm, or of the command."""
        self._probe.update(self.measured_q() if measured else self._config.q)
        return self._probe.get_transform_frame_to_world(self.site, "site")

    def site_error(self) -> tuple[float, float]:
        """Distance (m) and angle (rad) of the measured site from the last target."""
        if self._line is None:
            return 0.0, 0.0
        return _pose_error(self.site_pose(measured=True), self._line.goal)

    # --- commands ------------------------------------------------------------------------------
    def move_to(self, pose: PoseLike, frame: Literal["base", "world"] = "base",
                limits: MotionLimits | None = None) -> float:
        """Plan a straight-line move of the site to `pose`; returns its duration (s).

        `pose` is a mink.SE3, a 4x4 matrix, [x, y, z, qw, qx, qy, qz], or [x, y, z] to keep the current
        orientation. A new move replaces the current one and starts from the current command.
        Raises WorkspaceError or UnreachableError before anything moves.
        """
        start = self.site_pose(measured=False)
        goal = self._as_pose(pose, start.rotation())
        if frame == "world":
            goal = self.base_pose().inverse() @ goal
        position = goal.translation()
        ws = self.info.workspace
        if not ws.contains(position):
            raise WorkspaceError(self.info.name, position, ws)
        self._check_reachable(goal)

        lim = (limits or self.limits).clipped(self.info.motion_max)
        twist = (start.rotation().inverse() @ goal.rotation()).log()
        profile = _profile(float(np.linalg.norm(position - start.translation())), float(np.linalg.norm(twist)),
                           lim)
        line = _Line(start, goal, twist, profile)
        self._check_line(line)  # raises before the running move is touched
        self._start_move(line)
        return line.duration

    def move_joints(self, q: Sequence[float] | np.ndarray | None = None, speed_scale: float = 0.3) -> float:
        """Move every joint along a straight line in joint space to `q` (default: home); returns the duration.

        The joints start and stop together, each within `speed_scale` of its speed and acceleration limit.
        """
        q_goal = np.array(self.info.home if q is None else q, dtype=float)
        lo, hi = self._config.model.jnt_range.T
        if q_goal.shape != lo.shape or np.any(q_goal < lo) or np.any(q_goal > hi):
            raise UnreachableError(self.info.name, f"joint target {np.round(q_goal, 4).tolist()} is outside the "
                                   "joint limits", math.inf, math.inf)
        q_start = self._config.q.copy()
        delta = np.abs(q_goal - q_start)
        profile = None
        if delta.max() > 1e-9:
            moving = delta > 1e-9
            speed = speed_scale * np.array(self.info.joint_speed)[moving] / delta[moving]
            accel = speed_scale * np.array(self.info.joint_accel)[moving] / delta[moving]
            profile = TrapezoidProfile(float(speed.min()), float(accel.min()))
        self._probe.update(q_goal)
        goal = self._probe.get_transform_frame_to_world(self.site, "site")
        self._start_move(_JointLine(q_start, q_goal, goal, profile))
        return self._line.duration if self._line else 0.0

    def stop(self) -> None:
        """Abandon the current move and hold the present command."""
        self._done = True

    def step(self) -> None:
        """One control tick: advance the reference, one IK step, write the position actuators."""
        if not self._done:
            self._advance()
        self._write_ctrl()

    # --- internals -----------------------------------------------------------------------------
    def _start_move(self, line: _Line | _JointLine) -> None:
        self._line = line
        self._t = 0.0
        self._converged = self._settled = self._done = False
        self._error = None

    def _advance(self) -> None:
        line = self._line
        assert line is not None
        self._t += self.control_dt
        duration = line.duration
        moving = self._t < duration
        if not self._converged and isinstance(line, _JointLine):
            self._config.update(line.q(line.profile(self._t) if line.profile else 1.0))
            if not moving:
                self._converged, self._t_converged = True, self._t
        elif not self._converged and isinstance(line, _Line):
            reference = line.pose(line.profile(self._t) if line.profile else 1.0)
            dist, angle = self._track(self._config, reference, self.control_dt, moving)
            if moving and (dist > TRACK_TOL_M or angle > TRACK_TOL_RAD):
                self._fail("cannot follow the straight line (joint limits, speed limits or a singularity)",
                           dist, angle)
                return
            if not moving and dist < self.position_tol and angle < self.orientation_tol:
                self._converged, self._t_converged = True, self._t
            elif not moving and self._t > duration + self.settle_timeout:
                self._fail("IK did not converge on the target", dist, angle)
                return
        if self._converged:
            dist, angle = self.site_error()
            speed = float(np.abs(self.data.qvel[self._dof_adr]).max())
            if dist < self.settle_tol and angle < 10 * self.orientation_tol and speed < 1e-3:
                self._settled = self._done = True
            elif self._t > self._t_converged + self.settle_timeout:  # e.g. held back by a contact
                self._done = True

    def _track(self, config: mink.Configuration, reference: mink.SE3, dt: float, moving: bool) -> tuple[float, float]:
        """One IK step of `config` towards `reference`; returns the distance and angle left."""
        self._frame.set_target(reference)
        # While moving the posture pulls towards home; at the end it targets the present command so it
        # cannot bias where the site comes to rest.
        self._posture.set_target(self._home if moving else config.q)
        velocity = _solve_ik(config, [self._frame, self._posture], dt, self.solver, damping=1e-4,
                             limits=self._ik_limits)
        config.integrate_inplace(velocity, dt)
        return _pose_error(config.get_transform_frame_to_world(self.site, "site"), reference)

    def _check_line(self, line: _Line) -> None:
        """Follow the whole line kinematically at coarse steps; refuse it if the IK falls behind."""
        if line.profile is None:
            return
        probe = self._probe
        probe.update(self._config.q)
        # one check per 20 ms of the profile, two at least: a 0.25 mm press step lasts ~35 ms (10 checks of it were
        # ~5 % of the rig's time in the probe)
        n = min(100, max(2, math.ceil(line.profile.duration / 0.02)))
        dt = line.profile.duration / n
        for i in range(1, n + 1):
            s = line.profile(i * dt)
            reference = line.pose(s)
            for _ in range(2):
                dist, angle = self._track(probe, reference, dt / 2, moving=True)
            if dist > TRACK_TOL_M or angle > TRACK_TOL_RAD:
                raise UnreachableError(self.info.name, f"the straight line leaves the reachable space at "
                                       f"{s:.0%} of the way (joint limits, speed limits or a singularity)",
                                       dist, angle)

    def _check_reachable(self, goal: mink.SE3, iterations: int = 300) -> None:
        """Solve IK to the goal offline from the present command; refuse if it stalls short of it."""
        probe = self._probe
        probe.update(self._config.q)
        frame = mink.FrameTask(self.site, "site", position_cost=1.0, orientation_cost=1.0, lm_damping=1e-3)
        frame.set_target(goal)
        posture = mink.PostureTask(probe.model, cost=1e-2)
        limits = [self._ik_limits[0]]
        dist = angle = math.inf
        for _ in range(iterations):
            posture.set_target(probe.q)  # regularise only: no pull away from the goal
            velocity = _solve_ik(probe, [frame, posture], 1.0, self.solver, damping=1e-4, limits=limits)
            probe.integrate_inplace(velocity, 1.0)
            dist, angle = _pose_error(probe.get_transform_frame_to_world(self.site, "site"), goal)
            if dist < self.position_tol and angle < self.orientation_tol:
                return
        raise UnreachableError(self.info.name, "no joint configuration reaches the target", dist, angle)

    def _fail(self, reason: str, dist: float, angle: float) -> None:
        self._error = UnreachableError(self.info.name, reason, dist, angle)
        self._done = True

    def _write_ctrl(self) -> None:
        self.data.ctrl[self._act_ids] = self._config.q

    @staticmethod
    def _as_pose(pose: PoseLike, keep: mink.SO3) -> mink.SE3:
        if isinstance(pose, mink.SE3):
            return pose
        array = np.asarray(pose, dtype=float)
        if array.shape == (4, 4):
            return mink.SE3.from_matrix(array)
        if array.shape == (3,):
            return mink.SE3.from_rotation_and_translation(keep, array)
        if array.shape == (7,):
            rotation = mink.SO3(wxyz=array[3:] / np.linalg.norm(array[3:]))
            return mink.SE3.from_rotation_and_translation(rotation, array[:3])
        raise ValueError(f"a pose is an SE3, a 4x4 matrix, 7 or 3 numbers; got shape {array.shape}")


def _profile(distance: float, angle: float, limits: MotionLimits) -> TrapezoidProfile | None:
    """One profile for both position and orientation, so each stays inside its own limits."""
    if distance < 1e-9 and angle < 1e-9:
        return None
    speed = min(limits.linear_speed / max(distance, 1e-12), limits.angular_speed / max(angle, 1e-12))
    accel = min(limits.linear_accel / max(distance, 1e-12), limits.angular_accel / max(angle, 1e-12))
    return TrapezoidProfile(speed, accel)


# The IK runs every 4 ms control step of every move (two per rig tick), so its Python overhead is much of the rig's
# time while the arm moves. The two helpers below give bit for bit what mink gives (tests/sim_rig/control), faster.

def _solve_ik(config: mink.Configuration, tasks: Sequence[mink.Task], dt: float, solver: str, damping: float,
              limits: Sequence[mink.Limit]) -> np.ndarray:
    """`mink.solve_ik`; with DAQP, the QP `mink.build_ik` gives goes to `daqp.solve` as qpsolvers would send it,
    without qpsolvers' checks and mink's limit check (it only warns): ~135 µs against ~170 (timeit)."""
    if solver != "daqp":
        return mink.solve_ik(config, tasks, dt, solver, damping=damping, limits=limits)
    problem = mink.build_ik(config, tasks, dt, damping, limits)
    h = problem.h
    x, _, exitflag, _ = daqp.solve(problem.P, problem.q, problem.G, h, np.full(h.size, -1e30), np.zeros(h.size, c_int))
    if exitflag <= 0:
        raise mink.NoSolutionFound(solver)
    return x / dt


def _pose_error(actual: mink.SE3, target: mink.SE3) -> tuple[float, float]:
    """Distance and angle from `target` to `actual`: the norm of mink's `(target⁻¹ ∘ actual).log()` by the same
    MuJoCo calls, without building its objects (~12 µs, not ~30)."""
    a, t = actual.wxyz_xyz, target.wxyz_xyz
    dist = float(np.linalg.norm(a[4:] - t[4:]))
    inverse, q = np.empty(4), np.empty(4)
    mujoco.mju_negQuat(inverse, t[:4])
    mujoco.mju_mulQuat(q, inverse, a[:4])
    q *= np.sign(q[0])
    axis = q[1:]
    norm = mujoco.mju_normalize3(axis)
    if norm < 1e-10:  # mink's epsilon for float64
        return dist, 0.0
    return dist, float(np.linalg.norm(2 * np.arctan2(norm, q[0]) * axis))

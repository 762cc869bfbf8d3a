"""Two interchangeable ways to move the board and see it: the rig's `World` directly (tests, the fast
path) or the platform's services over Zenoh (ARM_COMMAND, CAMERA_RGBD, SET_EXTRINSICS).

A driver moves the board towards a sampled pose and reports the gripper pose the arm *measures* there
(the hand-eye input; where the board really ended up is what the camera sees), grabs a frame taken
after the arm came to rest, and hands the result to whoever publishes extrinsics.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from schemas.arm import ArmCommandRequest, ArmState, MoveTo
from schemas.base import Transform
from schemas.sensors import ExtrinsicsUpdate, RgbdFrame
from schemas.topics import ARM_COMMAND, ARM_STATE, CAMERA_RGBD, SET_EXTRINSICS
from services.calibration.board import camera_matrix
from services.calibration.geometry import from_pose, invert, to_pose
from services.calibration.ik import BoardIK
from services.calibration.sampling import SampledPose
from services.core.waiting import within

MOVE_TIMEOUT_SIM_S = 15.0  # a joint move across the workspace takes ~3 s at the calibration speed
# Cartesian waypoints along a joint-space path: short enough that the arm's local, straight-line IK
# follows the path instead of falling into another branch (or a joint limit) on the way.
WAYPOINT_STEP_RAD = 0.3


def waypoints(ik: BoardIK, q_from: np.ndarray, q_to: np.ndarray, tcp_T_board: np.ndarray,
              max_step_rad: float = WAYPOINT_STEP_RAD) -> list[np.ndarray]:
    """base_T_tcp poses along the straight joint-space line from `q_from` to `q_to` (the last is the goal).

    Arms that take only Cartesian targets (ARM_COMMAND's MoveTo) reach a wrist-over pose this way.
    """
    steps = max(1, int(np.ceil(np.abs(q_to - q_from).max() / max_step_rad)))
    board_T_tcp = invert(tcp_T_board)
    return [ik.board_pose(q_from + (q_to - q_from) * (i / steps)) @ board_T_tcp for i in range(1, steps + 1)]


@dataclass(frozen=True)
class Frame:
    rgb: np.ndarray
    camera: np.ndarray  # 3×3 camera matrix
    distortion: np.ndarray


class Driver(Protocol):
    ik: BoardIK

    async def move_board(self, pose: SampledPose) -> np.ndarray | None:
        """Move; base_T_gripper as measured at rest, or None when the arm could not get there."""

    async def capture(self) -> Frame: ...

    async def publish(self, transform: Transform) -> Transform | None:
        """Hand the result to the extrinsics store; None where there is none (the bare world)."""

    async def close(self) -> None: ...


class WorldDriver:
    """The rig's World, stepped in this process. Moves go through joint space (see `ik.py` for why), or
    with `cartesian=True` as Cartesian waypoints, the way `BusDriver` has to drive the arm service."""

    def __init__(self, world: object, speed_scale: float = 0.5, ik: BoardIK | None = None,
                 cartesian: bool = False) -> None:
        from sim_rig.world import World  # imports mujoco: after MUJOCO_GL is set by the caller

        assert isinstance(world, World)
        if world.arm is None or world.scene.arm_tool != "charuco":
            raise ValueError("the world must carry the ChArUco board: Scene(arm='ufactory_850', arm_tool='charuco')")
        self.world = world
        self.controller = world.arm.controller
        self.speed_scale = speed_scale
        self.ik = ik or BoardIK(world.scene.arm)
        self.cartesian = cartesian

    async def move_board(self, pose: SampledPose) -> np.ndarray | None:
        from sim_rig.control.errors import UnreachableError, WorkspaceError

        measured = self.controller.measured_q()
        q = self.ik.solve(pose.base_T_board, near=measured) if self.cartesian or pose.q is None else pose.q
        if q is None:
            return None
        if not self.cartesian:
            self.controller.move_joints(q, speed_scale=self.speed_scale)
            return self._finish()
        # The controller's TCP is its own tool model's; relate it to the board through the joints.
        tcp_T_board = invert(self.controller.site_pose(measured=True).as_matrix()) @ self.ik.board_pose(measured)
        for target in waypoints(self.ik, measured, q, tcp_T_board):
            try:
                self.controller.move_to(target)
            except (UnreachableError, WorkspaceError):
                return None
            if self._finish() is None:
                return None
        return self._finish()

    def _finish(self) -> np.ndarray | None:
        deadline = self.world.time + MOVE_TIMEOUT_SIM_S
        while not self.controller.done and self.world.time < deadline:
            self.world.step(0.1)
        if not self.controller.settled:  # blocked (a contact) or still swinging: its pose is not trustworthy
            return None
        return self.controller.site_pose(measured=True).as_matrix()

    async def capture(self) -> Frame:
        rgb, _ = self.world.render_rgbd(noise=False)  # depth noise only: colour is unaffected
        return Frame(rgb, camera_matrix(*self.world.intrinsics()), np.zeros(5))

    async def publish(self, transform: Transform) -> Transform | None:
        return None

    async def close(self) -> None:
        return None


class BusDriver:
    """The arm and sensors services over Zenoh: MoveTo on ARM_COMMAND, frames from CAMERA_RGBD, and the
    result stored with SET_EXTRINSICS.

    ARM_COMMAND moves the TCP along straight lines, which cannot turn the wrist over from the tool-down
    home; so each move is a chain of MoveTo waypoints along the joint-space path to an IK solution. The
    TCP the arm reports is related to the board through the reported joints (`tcp_T_board`), so
    whichever tool frame the arm service uses, the targets land the board where it was sampled.
    """

    def __init__(self, node: object, *, arm: str = "main", camera: str = "table", speed_mps: float = 0.2,
                 ik: BoardIK | None = None, frame_timeout_s: float = 5.0, state_timeout_s: float = 5.0) -> None:
        from services.core import Node

        assert isinstance(node, Node)
        self.node = node
        self.arm, self.camera, self.speed_mps = arm, camera, speed_mps
        self.ik = ik or BoardIK()
        self.frame_timeout_s, self.state_timeout_s = frame_timeout_s, state_timeout_s
        self._frames = node.subscribe(CAMERA_RGBD, camera=camera)
        self._states = node.subscribe(ARM_STATE, arm=arm)
        self._state: ArmState | None = None

    def _joints(self, state: ArmState) -> np.ndarray:
        names = state.joints.names
        if all(j in names for j in self.ik.info.joints):
            return np.array([state.joints.position[names.index(j)] for j in self.ik.info.joints])
        return np.array(state.joints.position[: self.ik.info.dof])

    async def _current(self) -> ArmState:
        if self._state is None:
            state = await within(self._states.recv(), self.state_timeout_s)
            if state is None:
                raise ConnectionError(f"arm {self.arm!r}: state subscription closed")
            self._state = state
        return self._state

    async def move_board(self, pose: SampledPose) -> np.ndarray | None:
        from services.core import ServiceError

        state = await self._current()
        q_now = self._joints(state)
        q = self.ik.solve(pose.base_T_board, near=q_now)
        if q is None:
            return None
        tcp_T_board = invert(from_pose(state.tcp)) @ self.ik.board_pose(q_now)
        result = None
        for target in waypoints(self.ik, q_now, q, tcp_T_board):
            request = ArmCommandRequest(command=MoveTo(pose=to_pose(target), speed_mps=self.speed_mps))
            try:
                result = await self.node.call(ARM_COMMAND, request, arm=self.arm)
            except ServiceError:  # out of workspace, unreachable, busy: this pose is skipped
                self._state = None  # the arm stopped somewhere on the way: read where
                return None
            if not result.ok or result.final_state is None:
                self._state = None
                return None
            self._state = result.final_state
        assert result is not None and result.final_state is not None
        return from_pose(result.final_state.tcp)

    async def capture(self) -> Frame:
        # Only a frame stamped after the arm came to rest shows the board where the arm says it is
        # (stamps are the rig's clock on the rig, the wall clock on hardware: the same clock as the arm's).
        settled_at = self._state.stamp.t if self._state is not None else -np.inf
        frame = await within(self._frame_after(settled_at), self.frame_timeout_s)
        k = frame.intrinsics
        return Frame(frame.rgb, camera_matrix(k.fx, k.fy, k.cx, k.cy), np.array(k.distortion, dtype=float))

    async def _frame_after(self, t: float) -> RgbdFrame:
        while True:
            frame = await self._frames.recv()
            if frame is None:
                raise ConnectionError(f"camera {self.camera!r}: frame subscription closed")
            if frame.stamp.t >= t:
                return frame

    async def publish(self, transform: Transform) -> Transform | None:
        return await self.node.call(SET_EXTRINSICS, ExtrinsicsUpdate(camera=self.camera, transform=transform),
                                    camera=self.camera)

    async def close(self) -> None:
        self.node.release(self._frames)
        self.node.release(self._states)

"""The task rig's device streams: a `Snapshot` of one control step as the TactEx rig's messages,
published in an order a consumer can rely on (the table camera last, see `Streams.publish`)."""

from __future__ import annotations

import time

import mink
import numpy as np

from schemas.arm import ArmState, JointState
from schemas.base import Pose, Quaternion, Stamp, Vector3
from schemas.mulsa import TaskState
from schemas.rig import RigClock
from schemas.sensors import AudioChunk, CameraIntrinsics, RgbdFrame, ScaleReading, TactileFrame, Wrench
from schemas.topics import (
    RIG_ARM_STATE,
    RIG_AUDIO,
    RIG_CAMERA,
    RIG_CLOCK,
    RIG_SCALE,
    RIG_TACTILE,
    RIG_TASK_STATE,
    RIG_WRENCH,
)
from services.core import BadRequest, Node
from sim_rig.tasks.lockstep import Snapshot
from sim_rig.tasks.rig import AUDIO_RATE, WRIST_CAMERA
from sim_rig.tasks.settings import TaskRigSettings
from sim_rig.world import CAMERA_NAME

MAX_DEPTH_M = 10.0  # a D435's range: the far plane (nothing hit) reads 0 = invalid


def pose_msg(pose: mink.SE3) -> Pose:
    p, q = pose.translation(), pose.rotation().wxyz
    return Pose(position=Vector3(x=float(p[0]), y=float(p[1]), z=float(p[2])),
                orientation=Quaternion(w=float(q[0]), x=float(q[1]), y=float(q[2]), z=float(q[3])))


def se3_of(pose: Pose) -> mink.SE3:
    q = pose.orientation
    wxyz = np.array([q.w, q.x, q.y, q.z], float)
    norm = float(np.linalg.norm(wxyz))
    if not np.isfinite(norm) or norm < 1e-6:
        raise BadRequest("the target's orientation is not a quaternion (zero or non-finite norm)")
    p = pose.position
    return mink.SE3.from_rotation_and_translation(mink.SO3(wxyz / norm), np.array([p.x, p.y, p.z], float))


class Streams:
    """The rig's device publishers under the TactEx rig's names (see `TaskRigSettings`)."""

    def __init__(self, node: Node, settings: TaskRigSettings, task: str) -> None:
        self.settings, self.task = settings, task
        s = settings
        self.cameras = {CAMERA_NAME: (s.camera, node.publisher(RIG_CAMERA, camera=s.camera)),
                        WRIST_CAMERA: (s.wrist_camera, node.publisher(RIG_CAMERA, camera=s.wrist_camera))}
        self.mics = [(s.gripper_mic, node.publisher(RIG_AUDIO, mic=s.gripper_mic)),
                     (s.base_mic, node.publisher(RIG_AUDIO, mic=s.base_mic))]  # the Observation's audio rows
        self.tactile = node.publisher(RIG_TACTILE, sensor=s.tactile_sensor)
        self.wrench = node.publisher(RIG_WRENCH, sensor=s.wrench_sensor)
        self.scale = node.publisher(RIG_SCALE, scale=s.scale)
        self.arm_state = node.publisher(RIG_ARM_STATE, arm=s.arm)
        self.task_state = node.publisher(RIG_TASK_STATE)
        self.clock = node.publisher(RIG_CLOCK)
        self.seq = 0
        self.last_arm_state: ArmState | None = None
        self._wall_start, self._sim_start = time.monotonic(), 0.0

    def _stamp(self, t: float, frame_id: str = "") -> Stamp:
        self.seq += 1
        return Stamp(t=t, seq=self.seq, frame_id=frame_id)

    def restart_clock(self, sim_time_s: float) -> None:
        """A new episode: its simulated clock starts over."""
        self._wall_start, self._sim_start = time.monotonic(), sim_time_s

    def publish(self, snap: Snapshot, variant: str, seed: int) -> None:
        """Audio, tactile, wrench, scale, arm state, task state, clock, wrist camera — and the table camera
        last, so whoever sees table frame t has been sent all the rest of step t before it."""
        obs, t = snap.observation, snap.time_s
        for (mic, pub), pcm in zip(self.mics, obs.audio, strict=True):
            # the samples of this control period, [t − dt, t)
            pub.put(AudioChunk(stamp=self._stamp(t - snap.dt_s, mic), mic=mic, sample_rate=AUDIO_RATE, channels=1,
                               pcm=np.ascontiguousarray(pcm, np.float32).reshape(-1, 1)))
        s = self.settings
        self.tactile.put(TactileFrame(stamp=self._stamp(t, s.tactile_sensor), sensor=s.tactile_sensor,
                                      image=obs.tactile))
        self.wrench.put(Wrench(stamp=self._stamp(t, "tcp"), sensor=s.wrench_sensor,
                               force=tuple(float(v) for v in snap.force), torque=tuple(float(v) for v in snap.torque),
                               joint_torques=[float(v) for v in obs.torques]))
        self.scale.put(ScaleReading(stamp=self._stamp(t, "scale"), scale=s.scale, grams=float(obs.scale_g)))
        self.last_arm_state = ArmState(
            stamp=self._stamp(t, "base"), arm=s.arm, tcp=pose_msg(snap.tcp), moving=False,
            gripper_width_m=snap.gripper_width_m,
            joints=JointState(names=snap.joint_names, position=snap.joint_positions.tolist(),
                              velocity=snap.joint_velocities.tolist(), effort=[float(v) for v in obs.torques]))
        self.arm_state.put(self.last_arm_state)
        self.task_state.put(TaskState(stamp=self._stamp(t), task=self.task, variant=variant, seed=seed,
                                      step=snap.step, success=snap.success, done=snap.done,
                                      info={k: float(v) for k, v in snap.info.items()}))
        wall = time.monotonic() - self._wall_start
        self.clock.put(RigClock(stamp=self._stamp(t), sim_time_s=t, mode="fast",
                                real_time_factor=(t - self._sim_start) / wall if wall > 0 else 0.0))
        for model_camera in (WRIST_CAMERA, CAMERA_NAME):  # the table camera last
            self._camera(snap, model_camera)

    def _camera(self, snap: Snapshot, model_camera: str) -> None:
        name, pub = self.cameras[model_camera]
        rgb = snap.observation.table if model_camera == CAMERA_NAME else snap.observation.wrist
        depth = snap.observation.depth[model_camera]
        depth = np.where(depth < MAX_DEPTH_M, depth, 0.0).astype(np.float32)
        fx, fy, cx, cy = snap.intrinsics[model_camera]
        height, width = depth.shape
        pub.put(RgbdFrame(stamp=self._stamp(snap.time_s, name), camera=name, rgb=rgb, depth=depth,
                          intrinsics=CameraIntrinsics(width=width, height=height, fx=fx, fy=fy, cx=cx, cy=cy)))

    def republish_arm_state(self) -> None:
        if self.last_arm_state is not None:
            self.arm_state.put(self.last_arm_state)

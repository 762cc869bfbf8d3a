"""Small pose helpers: quaternions (w, x, y, z), the tool-down posture, xArm's roll/pitch/yaw."""

from __future__ import annotations

import math

from schemas.base import Pose, Quaternion, Vector3

Quat = tuple[float, float, float, float]


def qmul(a: Quat, b: Quat) -> Quat:
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw)


def axis_angle(axis: tuple[float, float, float], angle: float) -> Quat:
    s = math.sin(angle / 2)
    return (math.cos(angle / 2), axis[0] * s, axis[1] * s, axis[2] * s)


def as_tuple(q: Quaternion) -> Quat:
    return (q.w, q.x, q.y, q.z)


def as_quaternion(q: Quat) -> Quaternion:
    n = math.sqrt(sum(c * c for c in q)) or 1.0
    return Quaternion(w=q[0] / n, x=q[1] / n, y=q[2] / n, z=q[3] / n)


def from_matrix(m: list[list[float]]) -> Quat:
    """Rotation matrix → unit quaternion (Shepperd's method)."""
    tr = m[0][0] + m[1][1] + m[2][2]
    if tr > 0:
        s = 2 * math.sqrt(tr + 1)
        return (s / 4, (m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s)
    i = max(range(3), key=lambda k: m[k][k])
    j, k = (i + 1) % 3, (i + 2) % 3
    s = 2 * math.sqrt(1 + m[i][i] - m[j][j] - m[k][k])
    q = [0.0, 0.0, 0.0, 0.0]
    q[0] = (m[k][j] - m[j][k]) / s
    q[1 + i] = s / 4
    q[1 + j] = (m[j][i] + m[i][j]) / s
    q[1 + k] = (m[k][i] + m[i][k]) / s
    return (q[0], q[1], q[2], q[3])


def tool_down(x: float, y: float) -> Quat:
    """Tool +z straight down, tool x pointing away from the base axis (the rig's probing posture)."""
    yaw = math.atan2(y, x) if math.hypot(x, y) > 1e-6 else 0.0
    c, s = math.cos(yaw), math.sin(yaw)
    return from_matrix([[c, s, 0.0], [s, -c, 0.0], [0.0, 0.0, -1.0]])


def to_rpy(q: Quat) -> tuple[float, float, float]:
    """Roll, pitch, yaw (rad) with R = Rz(yaw)·Ry(pitch)·Rx(roll), the convention of the xArm SDK."""
    w, x, y, z = q
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return roll, pitch, yaw


def from_rpy(roll: float, pitch: float, yaw: float) -> Quat:
    return qmul(axis_angle((0, 0, 1), yaw), qmul(axis_angle((0, 1, 0), pitch), axis_angle((1, 0, 0), roll)))


def pose(x: float, y: float, z: float, q: Quat = (1.0, 0.0, 0.0, 0.0)) -> Pose:
    return Pose(position=Vector3(x=x, y=y, z=z), orientation=as_quaternion(q))


def distance(a: Pose, b: Pose) -> float:
    pa, pb = a.position, b.position
    return math.dist((pa.x, pa.y, pa.z), (pb.x, pb.y, pb.z))


def angle_between(a: Pose, b: Pose) -> float:
    """Rotation angle (rad) between two poses' orientations."""
    qa, qb = as_tuple(a.orientation), as_tuple(b.orientation)
    dot = abs(sum(x * y for x, y in zip(qa, qb, strict=True))) / math.sqrt(
        sum(x * x for x in qa) * sum(y * y for y in qb))
    return 2 * math.acos(min(dot, 1.0))

"""Small SE(3) helpers on 4×4 homogeneous matrices (metres, radians inside, degrees only for reports)."""

from __future__ import annotations

import math

import numpy as np

from schemas.base import Pose, Quaternion, Vector3


def make(rotation: np.ndarray, translation: np.ndarray) -> np.ndarray:
    transform = np.eye(4)
    transform[:3, :3] = rotation
    transform[:3, 3] = np.asarray(translation, dtype=float).ravel()
    return transform


def invert(transform: np.ndarray) -> np.ndarray:
    rotation = transform[:3, :3]
    return make(rotation.T, -rotation.T @ transform[:3, 3])


def rotation_angle_deg(a: np.ndarray, b: np.ndarray) -> float:
    """Angle of the rotation taking a's orientation to b's (only the 3×3 parts are read)."""
    cos = (np.trace(a[:3, :3].T @ b[:3, :3]) - 1.0) / 2.0
    return math.degrees(math.acos(float(np.clip(cos, -1.0, 1.0))))


def translation_mm(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.linalg.norm(a[:3, 3] - b[:3, 3])) * 1000.0


def project_rotation(matrix: np.ndarray) -> np.ndarray:
    """Nearest rotation matrix (SVD): averages of rotations and JSON round trips drift off SO(3)."""
    u, _, vt = np.linalg.svd(matrix)
    rotation = u @ vt
    if np.linalg.det(rotation) < 0:
        u[:, -1] *= -1
        rotation = u @ vt
    return rotation


def mean_transform(transforms: list[np.ndarray]) -> np.ndarray:
    """Chordal mean of the rotations, arithmetic mean of the translations."""
    rotation = project_rotation(np.sum([t[:3, :3] for t in transforms], axis=0))
    return make(rotation, np.mean([t[:3, 3] for t in transforms], axis=0))


def to_pose(transform: np.ndarray) -> Pose:
    """4×4 → schemas Pose (quaternion scalar first)."""
    r = project_rotation(transform[:3, :3])
    w = math.sqrt(max(0.0, 1.0 + r[0, 0] + r[1, 1] + r[2, 2])) / 2.0
    if w > 1e-6:
        x, y, z = (r[2, 1] - r[1, 2]) / (4 * w), (r[0, 2] - r[2, 0]) / (4 * w), (r[1, 0] - r[0, 1]) / (4 * w)
    else:  # 180° turn: take the axis from the largest diagonal entry
        i = int(np.argmax(np.diag(r)))
        j, k = (i + 1) % 3, (i + 2) % 3
        q = np.zeros(3)
        q[i] = math.sqrt(max(0.0, 1.0 + r[i, i] - r[j, j] - r[k, k])) / 2.0
        q[j] = (r[j, i] + r[i, j]) / (4 * q[i])
        q[k] = (r[k, i] + r[i, k]) / (4 * q[i])
        w = (r[k, j] - r[j, k]) / (4 * q[i])
        x, y, z = q
    p = transform[:3, 3]
    return Pose(position=Vector3(x=float(p[0]), y=float(p[1]), z=float(p[2])),
                orientation=Quaternion(w=float(w), x=float(x), y=float(y), z=float(z)))


def from_pose(pose: Pose) -> np.ndarray:
    q = np.array([pose.orientation.w, pose.orientation.x, pose.orientation.y, pose.orientation.z], dtype=float)
    w, x, y, z = q / np.linalg.norm(q)
    rotation = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])
    return make(rotation, [pose.position.x, pose.position.y, pose.position.z])

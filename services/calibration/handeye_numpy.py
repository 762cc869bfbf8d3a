"""Tsai–Lenz and Park–Martin hand-eye solves with `cv2.calibrateHandEye`'s interface and conventions.

Inputs are gripper→base and target→camera poses (lists of 3×3 and 3×1); the output is camera→gripper.
With G_i = base_T_gripper, C_i = camera_T_board and X = gripper_T_camera, every pair of stations
gives A X = X B with A = G_j⁻¹ G_i and B = C_j C_i⁻¹ (the board is fixed in the base frame in
OpenCV's eye-in-hand setting; passing inverted gripper poses turns it into eye-to-hand unchanged).
"""

from __future__ import annotations

import itertools

import numpy as np
from scipy.spatial.transform import Rotation

from services.calibration.geometry import invert, make, project_rotation


def _skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def _motions(gripper2base: list[np.ndarray], target2cam: list[np.ndarray]) -> list[tuple[np.ndarray, np.ndarray]]:
    """(A, B) for every pair of stations: more pairs than consecutive ones average out the noise."""
    pairs = []
    for i, j in itertools.combinations(range(len(gripper2base)), 2):
        a = invert(gripper2base[j]) @ gripper2base[i]
        b = target2cam[j] @ invert(target2cam[i])
        pairs.append((a, b))
    return pairs


def _rotation_park(pairs: list[tuple[np.ndarray, np.ndarray]]) -> np.ndarray:
    """R_A R_X = R_X R_B ⇒ log R_A = R_X log R_B: orthogonal Procrustes on the rotation vectors."""
    m = np.zeros((3, 3))
    for a, b in pairs:
        m += np.outer(Rotation.from_matrix(b[:3, :3]).as_rotvec(), Rotation.from_matrix(a[:3, :3]).as_rotvec())
    w, v = np.linalg.eigh(m.T @ m)
    return v @ np.diag(1.0 / np.sqrt(np.maximum(w, 1e-18))) @ v.T @ m.T


def _rotation_tsai(pairs: list[tuple[np.ndarray, np.ndarray]]) -> np.ndarray:
    """Tsai–Lenz on modified Rodrigues vectors P = 2 sin(θ/2) n: skew(Pa + Pb) P' = Pb − Pa."""
    rows, rhs = [], []
    for a, b in pairs:
        pa, pb = (2 * np.sin(np.linalg.norm(r) / 2) * r / max(np.linalg.norm(r), 1e-12)
                  for r in (Rotation.from_matrix(a[:3, :3]).as_rotvec(), Rotation.from_matrix(b[:3, :3]).as_rotvec()))
        rows.append(_skew(pa + pb))
        rhs.append(pb - pa)
    p_prime = np.linalg.lstsq(np.vstack(rows), np.concatenate(rhs), rcond=None)[0]
    p = 2 * p_prime / np.sqrt(1 + p_prime @ p_prime)
    n2 = p @ p
    return (1 - n2 / 2) * np.eye(3) + 0.5 * (np.outer(p, p) + np.sqrt(4 - n2) * _skew(p))


def calibrate_hand_eye(r_gripper2base: list[np.ndarray], t_gripper2base: list[np.ndarray],
                       r_target2cam: list[np.ndarray], t_target2cam: list[np.ndarray],
                       method: str = "tsai") -> tuple[np.ndarray, np.ndarray]:
    """(R, t) of camera→gripper, as `cv2.calibrateHandEye` returns them."""
    gripper = [make(r, t) for r, t in zip(r_gripper2base, t_gripper2base, strict=True)]
    target = [make(r, t) for r, t in zip(r_target2cam, t_target2cam, strict=True)]
    pairs = _motions(gripper, target)
    rotation = project_rotation(_rotation_park(pairs) if method == "park" else _rotation_tsai(pairs))
    # (R_A − I) t_X = R_X t_B − t_A, stacked over all pairs.
    lhs = np.vstack([a[:3, :3] - np.eye(3) for a, _ in pairs])
    rhs = np.concatenate([rotation @ b[:3, 3] - a[:3, 3] for a, b in pairs])
    translation = np.linalg.lstsq(lhs, rhs, rcond=None)[0]
    return rotation, translation.reshape(3, 1)

"""The calibration board and its detection: ChArUco corners (cv2.aruco) → solvePnP → camera_T_board.

The board is the rig's own definition (`sim_rig.robots.charuco`: 7×5 squares of 25 mm, 18 mm
DICT_4X4_50 markers), the same print TactEx uses; its frame is OpenCV's (origin at the outer corner
of square (0, 0), z into the board).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import cv2
import numpy as np

from services.calibration.geometry import make
from sim_rig.robots import charuco

# Fewer corners than this give a PnP pose too sensitive to each corner's noise to be worth keeping.
MIN_CORNERS = 8


@lru_cache(maxsize=1)
def _detector() -> tuple[cv2.aruco.CharucoBoard, cv2.aruco.CharucoDetector]:
    board = charuco.board()
    return board, cv2.aruco.CharucoDetector(board)


@dataclass(frozen=True)
class Detection:
    camera_T_board: np.ndarray  # 4×4, metres, OpenCV camera axes
    corners: int  # ChArUco corners used
    reprojection_px: float  # RMS reprojection error of those corners


def camera_matrix(fx: float, fy: float, cx: float, cy: float) -> np.ndarray:
    return np.array([[fx, 0.0, cx], [0.0, fy, cy], [0.0, 0.0, 1.0]])


def detect_board(rgb: np.ndarray, camera: np.ndarray, distortion: np.ndarray | None = None,
                 min_corners: int = MIN_CORNERS) -> Detection | None:
    """The board's pose in an RGB image, or None when too few corners are found (e.g. it faces away)."""
    board, detector = _detector()
    gray = cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY) if rgb.ndim == 3 else rgb
    corners, ids, _, _ = detector.detectBoard(gray)
    if ids is None or len(ids) < min_corners:
        return None
    object_points = board.getChessboardCorners()[ids.ravel()].astype(np.float64)
    image_points = corners.reshape(-1, 2).astype(np.float64)
    dist = np.zeros(5) if distortion is None else np.asarray(distortion, dtype=float)
    ok, rvec, tvec = cv2.solvePnP(object_points, image_points, camera, dist, flags=cv2.SOLVEPNP_ITERATIVE)
    if not ok:
        return None
    # Levenberg–Marquardt polish: the iterative solver stops early on near-planar, near-frontal views.
    rvec, tvec = cv2.solvePnPRefineLM(object_points, image_points, camera, dist, rvec, tvec)
    projected, _ = cv2.projectPoints(object_points, rvec, tvec, camera, dist)
    rms = float(np.sqrt(np.mean(np.sum((projected.reshape(-1, 2) - image_points) ** 2, axis=1))))
    return Detection(make(cv2.Rodrigues(rvec)[0], tvec), len(ids), rms)

"""The ChArUco calibration board the arm carries for hand-eye calibration.

One definition serves both sides: the texture on the simulated board is drawn by OpenCV from the same
`CharucoBoard`, so a detector built with `board()` sees exactly the geometry the model has. The board
frame is OpenCV's: origin at the outer corner of square (0, 0), x along the 7 squares, y along the 5,
z into the board (away from the printed face). The `charuco_board` site in the MJCF is that frame.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

SQUARES = (7, 5)  # (along x, along y)
SQUARE_M = 0.025
MARKER_M = 0.018
DICTIONARY = cv2.aruco.DICT_4X4_50
PIXELS_PER_SQUARE = 200  # 1400 x 1000 px: sharp even in 1280x720 close-ups
TEXTURE = Path(__file__).parent / "ufactory_850" / "assets" / "charuco_7x5_25mm_4x4_50.png"


def board() -> cv2.aruco.CharucoBoard:
    """The board as OpenCV sees it: 7x5 squares of 25 mm, 18 mm DICT_4X4_50 markers."""
    return cv2.aruco.CharucoBoard(SQUARES, SQUARE_M, MARKER_M, cv2.aruco.getPredefinedDictionary(DICTIONARY))


def board_size_m() -> tuple[float, float]:
    return SQUARES[0] * SQUARE_M, SQUARES[1] * SQUARE_M


def texture_image() -> np.ndarray:
    """Grey image of the printed face, edge to edge (no margin), image x = board x, image y = board y."""
    size = (SQUARES[0] * PIXELS_PER_SQUARE, SQUARES[1] * PIXELS_PER_SQUARE)
    return board().generateImage(size, marginSize=0)


def write_texture(path: Path = TEXTURE) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(path), texture_image()):
        raise OSError(f"could not write {path}")
    return path


if __name__ == "__main__":
    print(write_texture())

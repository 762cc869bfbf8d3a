"""Image formation pieces of the GelSight simulation: background, shading, markers, noise.

All images here are float32 RGB at output resolution unless stated; nothing allocates per frame
more than it must (fresh multi-megabyte arrays cost page faults that dwarf the arithmetic).
"""

from __future__ import annotations

import cv2
import numpy as np

from sim_rig.tactile.config import Background, GelSightConfig, Light

_NOISE_BANK_MARGIN = 96  # px of extra bank on each axis: the range of random window offsets


def _normalised_grid(shape: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """Pixel-centre coordinates in half-frame units: x, y ∈ (−1, 1), y down."""
    h, w = shape
    y = (np.arange(h, dtype=np.float32) + 0.5) / h * 2.0 - 1.0
    x = (np.arange(w, dtype=np.float32) + 0.5) / w * 2.0 - 1.0
    return np.meshgrid(x, y)


def _window_sdf(bg: Background, shape: tuple[int, int]) -> np.ndarray:
    """Signed distance (output px, negative inside) to the rounded gel window."""
    x, y = _normalised_grid(shape)
    half = bg.window_half - bg.corner_radius
    qx = np.abs(x) - half
    qy = np.abs(y) - half
    outside = np.hypot(np.maximum(qx, 0.0), np.maximum(qy, 0.0))
    sdf = outside + np.minimum(np.maximum(qx, qy), 0.0) - bg.corner_radius
    return sdf * (min(shape) / 2.0)


def window_mask(bg: Background, shape: tuple[int, int]) -> np.ndarray:
    """1 inside the rounded gel window, 0 on the housing, a soft edge between (H×W float32)."""
    return np.clip(0.5 - _window_sdf(bg, shape) / bg.rim_softness_px, 0.0, 1.0).astype(np.float32)


def vignette(bg: Background, shape: tuple[int, int]) -> np.ndarray:
    """Radial light falloff of the lens (H×W float32, 1 at the centre)."""
    x, y = _normalised_grid(shape)
    return (1.0 - bg.vignetting * (x * x + y * y) / 2.0).astype(np.float32)


def background(bg: Background, shape: tuple[int, int]) -> np.ndarray:
    """The undeformed gel as the camera sees it, without markers (H×W×3 float32 RGB)."""
    x, y = _normalised_grid(shape)
    e = 0.85  # anchors sit near, not on, the frame edges, where the real tint is measured
    anchors = [
        ((0.0, 0.0), bg.centre), ((0.0, -e), bg.top), ((0.0, e), bg.bottom), ((-e, 0.0), bg.left),
        ((e, 0.0), bg.right), ((-e, -e), bg.top_left), ((e, -e), bg.top_right), ((-e, e), bg.bottom_left),
        ((e, e), bg.bottom_right),
    ]
    num = np.zeros((*shape, 3), np.float32)
    den = np.zeros(shape, np.float32)
    for (ax, ay), colour in anchors:
        w = np.exp(-((x - ax) ** 2 + (y - ay) ** 2) / (2.0 * bg.blend_width**2))
        num += w[..., None] * np.asarray(colour, np.float32)
        den += w
    tint = num / den[..., None] * vignette(bg, shape)[..., None]
    glow = np.exp(np.minimum(_window_sdf(bg, shape), 0.0) / bg.edge_glow_px)
    tint += glow[..., None] * np.asarray(bg.edge_glow, np.float32)
    inside = window_mask(bg, shape)[..., None]
    return (tint * inside + np.asarray(bg.rim, np.float32) * (1.0 - inside)).astype(np.float32)


def light_vectors(lights: tuple[Light, ...]) -> tuple[np.ndarray, np.ndarray]:
    """(L×3 unit directions in image axes (x right, y down, z towards the camera), L×3 RGB colours)."""
    az = np.radians([li.azimuth_deg for li in lights])
    el = np.radians([li.elevation_deg for li in lights])
    dirs = np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)], axis=1)
    colours = np.array([li.colour for li in lights], np.float64)
    return dirs.astype(np.float32), colours.astype(np.float32)


def shading(grad_x: np.ndarray, grad_y: np.ndarray, dirs: np.ndarray, colours: np.ndarray) -> np.ndarray:
    """Change of the image (h×w×3, grey levels) when the flat gel takes the given surface slopes.

    Lambertian: each light adds colour·(n·L − n₀·L) with n the unit normal of the deformed surface
    and n₀ = (0, 0, 1) the flat gel's.
    """
    inv = 1.0 / np.sqrt(1.0 + grad_x * grad_x + grad_y * grad_y)
    out = np.zeros((*grad_x.shape, 3), np.float32)
    for (lx, ly, lz), colour in zip(dirs, colours, strict=True):
        # normal of z = u(x, y) is (−u_x, −u_y, 1)/|·|; lit = max(0, n·L)
        lit = np.maximum((lz - lx * grad_x - ly * grad_y) * inv, 0.0) - lz
        out += lit[..., None] * colour
    return out


class MarkerPainter:
    """Draws the marker dots, anti-aliased at sub-pixel positions, by vectorised patch compositing."""

    def __init__(self, config: GelSightConfig, radius_scale: np.ndarray) -> None:
        px, py = config.output_pitch_mm
        m = config.markers
        self._rx = (m.radius_mm / px * radius_scale).astype(np.float32)[:, None, None]
        self._ry = (m.radius_mm / py * radius_scale).astype(np.float32)[:, None, None]
        self._contrast = np.float32(m.contrast)
        self._edge = np.float32(m.edge_px)
        half_w = int(np.ceil(self._rx.max() + m.edge_px)) + 2
        half_h = int(np.ceil(self._ry.max() + m.edge_px)) + 2
        self._dy, self._dx = np.mgrid[-half_h : half_h + 1, -half_w : half_w + 1].astype(np.int32)
        self._shape = config.output_shape

    def paint(self, image: np.ndarray, centres_px: np.ndarray) -> None:
        """Darken `image` (H×W×3 float32, in place) with markers centred at `centres_px` (N×2, x, y)."""
        h, w = self._shape
        cx = centres_px[:, 0].astype(np.float32)[:, None, None]
        cy = centres_px[:, 1].astype(np.float32)[:, None, None]
        cols = np.rint(cx).astype(np.int32) + self._dx
        rows = np.rint(cy).astype(np.int32) + self._dy
        ex = (cols - cx) / self._rx
        ey = (rows - cy) / self._ry
        # distance outside the ellipse in pixels (first-order signed distance), then a linear ramp
        rho = np.sqrt(ex * ex + ey * ey)
        dist_px = (rho - 1.0) * np.minimum(self._rx, self._ry)
        alpha = np.clip(0.5 - dist_px / self._edge, 0.0, 1.0)
        keep = (rows >= 0) & (rows < h) & (cols >= 0) & (cols < w) & (alpha > 0.0)
        r, c = rows[keep], cols[keep]
        image[r, c] *= (1.0 - self._contrast * alpha[keep])[:, None]


class NoiseBank:
    """Camera noise: a bank of correlated noise drawn once, from which each frame takes a random window.

    Drawing 512×512×3 fresh normals costs more than rendering the frame; a window at a random
    offset (with random sign) of a larger bank is, for frame-to-frame comparisons, as good as fresh
    noise. The bank has the real frames' statistics: per-channel σ, a little spatial correlation
    (they were resized from the camera's resolution) and a share common to the channels.
    """

    def __init__(self, config: GelSightConfig, rng: np.random.Generator) -> None:
        h, w = config.output_shape
        self._shape = (h, w)
        bh, bw = h + _NOISE_BANK_MARGIN, w + _NOISE_BANK_MARGIN
        independent = rng.standard_normal((bh, bw, 3), dtype=np.float32)
        shared = rng.standard_normal((bh, bw, 1), dtype=np.float32)
        rho = config.noise_channel_correlation
        bank = np.sqrt(1.0 - rho, dtype=np.float32) * independent + np.sqrt(rho, dtype=np.float32) * shared
        if config.noise_blur_px > 0.0:
            bank = cv2.GaussianBlur(bank, (0, 0), config.noise_blur_px, borderType=cv2.BORDER_REFLECT)
        bank *= (np.asarray(config.noise_sigma, np.float32) / bank.reshape(-1, 3).std(axis=0))
        self._bank = bank

    def sample(self, rng: np.random.Generator) -> np.ndarray:
        """An H×W×3 float32 view of the bank (do not write to it)."""
        h, w = self._shape
        dy, dx = rng.integers(0, _NOISE_BANK_MARGIN + 1, size=2)
        window = self._bank[dy : dy + h, dx : dx + w]
        return window if rng.random() < 0.5 else window[::-1, ::-1]

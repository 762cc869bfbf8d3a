"""GelSight Mini simulation with hardness physics (simulation.md's recipe, in NumPy/OpenCV).

A press is given as a gap map: per native pixel, the distance from the undeformed gel surface to the
object surface along the press axis (negative = interpenetration, +inf = no object), as the rig's
ray casts produce it. The gel takes its Hertz share of the interpenetration, k_gel/(k_gel + k_obj),
smoothed by the elastic layer (σ = thickness/2) and saturated at the gel thickness. The camera sees
the deformed surface lit by three coloured grazing lights over the flat gel's background, and the
9×7 marker grid dilated outwards by the imprint; then camera noise.

The smooth deformation fields are computed on a coarse grid (σ spans many native pixels) and the
shading is upsampled to the output: a 512×512 frame costs a few milliseconds.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from sim_rig.tactile import optics
from sim_rig.tactile.config import GelSightConfig, Light, default_config, setup_b
from sim_rig.tactile.hardness import contact_modulus_mpa, gel_share, hertz_force_n

__all__ = ["GelSightConfig", "GelSightSim", "Light", "TactilePress", "default_config", "setup_b"]

_COARSE_SAMPLES_PER_SIGMA = 4.0  # coarse-grid pixels per smoothing σ: enough for a smooth field


@dataclass(frozen=True)
class TactilePress:
    """One simulated GelSight frame under load, with the ground truth that produced it."""

    image: np.ndarray  # output_shape×3 uint8 RGB
    markers_px: np.ndarray  # N×2 float32, marker centres (x, y) in output pixels
    marker_displacement_px: np.ndarray  # N×2 float32, true motion of each marker from rest, output pixels
    gel_depth_mm: np.ndarray  # native_shape float32 (mm), how far the gel surface is pushed in
    force_n: float  # Hertz estimate of the normal force
    gel_share: float  # fraction of the interpenetration the gel takes
    max_interpenetration_mm: float
    saturated: bool  # the gel reached its thickness somewhere (pressed to the sensor's limit)


class GelSightSim:
    """A simulated sensor. Its static look (marker irregularities) and its noise come from `seed`.

    Not thread-safe: frames are composed in buffers the instance reuses (one instance per sensor).
    """

    def __init__(self, config: GelSightConfig | None = None, seed: int = 0) -> None:
        self.config = cfg = config or default_config()
        static_rng, noise_rng = (np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(2))
        self._noise_rng = noise_rng
        h, w = cfg.output_shape
        nh, nw = cfg.native_shape
        self._native_pitch = cfg.native_pitch_mm

        # coarse grid for the smooth deformation fields
        sigma_native_px = cfg.gel_thickness_mm / 2.0 / max(self._native_pitch)
        factor = int(np.clip(sigma_native_px // _COARSE_SAMPLES_PER_SIGMA, 1, 8))
        self._coarse_shape = (max(1, nh // factor), max(1, nw // factor))
        ch, cw = self._coarse_shape
        self._coarse_pitch = (cfg.sensing_mm[0] / cw, cfg.sensing_mm[1] / ch)

        self._background = optics.background(cfg.background, cfg.output_shape)
        self._window = np.repeat(optics.window_mask(cfg.background, cfg.output_shape)[..., None], 3, axis=2)
        self._window *= optics.vignette(cfg.background, cfg.output_shape)[..., None]
        self._light_dirs, self._light_colours = optics.light_vectors(cfg.lights)

        m = cfg.markers
        gx = (np.arange(m.columns) - (m.columns - 1) / 2.0) * m.spacing_mm
        gy = (np.arange(m.rows) - (m.rows - 1) / 2.0) * m.spacing_mm
        mx, my = np.meshgrid(gx, gy)  # row-major: markers ordered row by row, top-left first
        rest_mm = np.stack([mx.ravel(), my.ravel()], axis=1)
        rest_mm += static_rng.normal(0.0, m.jitter_mm, rest_mm.shape)
        self._rest_mm = rest_mm
        self._rest_px = self._mm_to_output_px(rest_mm).astype(np.float32)
        radius_scale = np.clip(1.0 + m.radius_jitter * static_rng.standard_normal(len(rest_mm)), 0.7, 1.3)
        self._painter = optics.MarkerPainter(cfg, radius_scale)
        self._noise = optics.NoiseBank(cfg, static_rng) if max(cfg.noise_sigma) > 0.0 else None
        # marker rest positions in coarse-grid pixel coordinates, for sampling the displacement field
        cx = (rest_mm[:, 0] + cfg.sensing_mm[0] / 2.0) / self._coarse_pitch[0] - 0.5
        cy = (rest_mm[:, 1] + cfg.sensing_mm[1] / 2.0) / self._coarse_pitch[1] - 0.5
        self._sample_x = cx.astype(np.float32)[None, :]
        self._sample_y = cy.astype(np.float32)[None, :]

        # reused per-frame buffers (see optics' note on page faults)
        self._canvas = np.empty((h, w, 3), np.float32)
        self._shade_up = np.empty((h, w, 3), np.float32)
        self._rest: np.ndarray | None = None

    # -- geometry -------------------------------------------------------------------------------
    def _mm_to_output_px(self, xy_mm: np.ndarray) -> np.ndarray:
        px, py = self.config.output_pitch_mm
        w_mm, h_mm = self.config.sensing_mm
        return np.stack([(xy_mm[:, 0] + w_mm / 2.0) / px - 0.5, (xy_mm[:, 1] + h_mm / 2.0) / py - 0.5], axis=1)

    @property
    def rest_markers_px(self) -> np.ndarray:
        """N×2 float32 marker centres (x, y) of the unloaded sensor, output pixels."""
        return self._rest_px.copy()

    # -- frames ---------------------------------------------------------------------------------
    def reference(self) -> np.ndarray:
        """An unloaded frame (output_shape×3 uint8 RGB), with fresh noise."""
        np.copyto(self._canvas, self._rest_canvas())
        return self._finish()

    def _rest_canvas(self) -> np.ndarray:
        """The unloaded gel before noise (background and markers at rest), painted once: frames of a pad in air
        are most of a probe's, and painting the 63 markers was ~1.3 ms of such a frame's ~2.9 ms."""
        if self._rest is None:
            self._rest = self._background.copy()
            self._painter.paint(self._rest, self._rest_px)
        return self._rest

    def unloaded(self, shore00: float) -> TactilePress:
        """What `press` gives when nothing interpenetrates the gel, without its physics (all of it is zero then)."""
        cfg = self.config
        np.copyto(self._canvas, self._rest_canvas())
        return TactilePress(image=self._finish(), markers_px=self._rest_px.copy(),
                            marker_displacement_px=np.zeros_like(self._rest_px),
                            gel_depth_mm=np.zeros(cfg.native_shape, np.float32), force_n=0.0,
                            gel_share=gel_share(cfg.gel_young_mpa, shore00, gel_poisson=cfg.gel_poisson),
                            max_interpenetration_mm=0.0, saturated=False)

    def press(self, gap_mm: np.ndarray, shore00: float, shear_mm: tuple[float, float] = (0.0, 0.0)) -> TactilePress:
        """Frame of the gel pressed against an object of the given Shore 00 hardness.

        `gap_mm` is normally at native resolution; any grid over the sensing area is accepted (the
        interpenetration is resampled). `shear_mm` moves the markers in contact sideways (x, y in
        mm), as sliding does.
        """
        gap = np.asarray(gap_mm, dtype=np.float32)
        if gap.ndim != 2 or min(gap.shape) < 2:
            raise ValueError(f"gap map must be a 2-D grid over the sensing area, got shape {gap.shape}")
        with np.errstate(invalid="ignore"):
            delta = np.where(gap < 0.0, -gap, np.float32(0.0))  # NaN and +inf: no contact
        if not delta.any():
            return self.unloaded(shore00)
        return self._loaded(delta, shore00, shear_mm)

    def _loaded(self, delta: np.ndarray, shore00: float, shear_mm: tuple[float, float]) -> TactilePress:
        cfg = self.config
        share = gel_share(cfg.gel_young_mpa, shore00, gel_poisson=cfg.gel_poisson)
        pixel_area = cfg.sensing_mm[0] * cfg.sensing_mm[1] / delta.size
        force = hertz_force_n(delta, pixel_area,
                              contact_modulus_mpa(cfg.gel_young_mpa, shore00, gel_poisson=cfg.gel_poisson))

        u = self._gel_depth_coarse(delta, share)
        displacement_mm = self._marker_displacement_mm(u, shear_mm)
        disp_px = (displacement_mm / np.asarray(cfg.output_pitch_mm)).astype(np.float32)
        markers_px = self._rest_px + disp_px

        np.copyto(self._canvas, self._background)
        if u.max() > 0.0:
            self._add_shading(u)
        self._painter.paint(self._canvas, markers_px)
        image = self._finish()

        nh, nw = cfg.native_shape
        depth = cv2.resize(u, (nw, nh), interpolation=cv2.INTER_LINEAR)
        return TactilePress(
            image=image,
            markers_px=markers_px,
            marker_displacement_px=disp_px,
            gel_depth_mm=depth,
            force_n=force,
            gel_share=share,
            max_interpenetration_mm=float(delta.max(initial=0.0)),
            saturated=bool(u.max() >= cfg.gel_thickness_mm - 1e-6),
        )

    # -- physics --------------------------------------------------------------------------------
    def _blur_coarse(self, field: np.ndarray, sigma_mm: float, border: int = cv2.BORDER_REPLICATE) -> np.ndarray:
        sx = sigma_mm / self._coarse_pitch[0]
        sy = sigma_mm / self._coarse_pitch[1]
        return cv2.GaussianBlur(field, (0, 0), sigmaX=sx, sigmaY=sy, borderType=border)

    def _gel_depth_coarse(self, delta: np.ndarray, share: float) -> np.ndarray:
        """Gel indentation (mm) on the coarse grid: Hertz share, elastic smoothing, saturation."""
        ch, cw = self._coarse_shape
        u = cv2.resize(delta, (cw, ch), interpolation=cv2.INTER_AREA)
        u *= np.float32(share)
        t = self.config.gel_thickness_mm
        u = self._blur_coarse(u, t / 2.0)
        np.minimum(u, np.float32(t), out=u)  # the gel cannot be pushed through its backing
        return u

    def _slopes(self, field: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(∂/∂x, ∂/∂y) of a coarse-grid field in mm/mm."""
        gx = cv2.Sobel(field, cv2.CV_32F, 1, 0, ksize=3, scale=1.0 / (8.0 * self._coarse_pitch[0]),
                       borderType=cv2.BORDER_REPLICATE)
        gy = cv2.Sobel(field, cv2.CV_32F, 0, 1, ksize=3, scale=1.0 / (8.0 * self._coarse_pitch[1]),
                       borderType=cv2.BORDER_REPLICATE)
        return gx, gy

    def _marker_displacement_mm(self, u: np.ndarray, shear_mm: tuple[float, float]) -> np.ndarray:
        """Outward dilation of the markers: u convolved with the radial kernel (r/σ)·G_σ(r).

        That convolution equals −σ·∇(G_σ ∗ u), so it is a blur and a gradient, sampled at the
        markers' rest positions (material points).
        """
        m = self.config.markers
        if u.max() <= 0.0:
            return np.zeros((len(self._rest_mm), 2))
        # outside the sensing area the gel is held by the housing (not indented): zero padding, so a
        # press wider than the pad still squeezes the gel outwards and the markers keep moving
        smooth = self._blur_coarse(u, m.dilation_sigma_mm, cv2.BORDER_CONSTANT)
        gx, gy = self._slopes(smooth)
        scale = -m.dilation_gain * m.dilation_sigma_mm
        dx = cv2.remap(gx, self._sample_x, self._sample_y, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
        dy = cv2.remap(gy, self._sample_x, self._sample_y, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
        disp = np.stack([dx[0], dy[0]], axis=1).astype(np.float64) * scale
        if shear_mm != (0.0, 0.0):
            # sliding drags the markers in contact along; weight by the local share of the imprint
            w = cv2.remap(smooth, self._sample_x, self._sample_y, cv2.INTER_LINEAR,
                          borderMode=cv2.BORDER_REPLICATE)[0] / float(smooth.max())
            disp += w[:, None].astype(np.float64) * np.asarray(shear_mm, np.float64)
        return disp

    # -- optics ---------------------------------------------------------------------------------
    def _add_shading(self, u: np.ndarray) -> None:
        gx, gy = self._slopes(u)
        shade = optics.shading(gx, gy, self._light_dirs, self._light_colours)
        h, w = self.config.output_shape
        cv2.resize(shade, (w, h), dst=self._shade_up, interpolation=cv2.INTER_LINEAR)
        self._shade_up *= self._window  # no light change on the housing; the lens vignettes it too
        self._canvas += self._shade_up

    def _finish(self) -> np.ndarray:
        """Add camera noise and quantise the canvas to uint8."""
        if self._noise is not None:
            self._canvas += self._noise.sample(self._noise_rng)
        np.clip(self._canvas, 0.0, 255.0, out=self._canvas)
        self._canvas += 0.5  # round to nearest on the truncating cast
        return self._canvas.astype(np.uint8)


def pixel_centres_mm(config: GelSightConfig) -> tuple[np.ndarray, np.ndarray]:
    """(x, y) of every native pixel centre in mm from the pad centre (x right, y down), native_shape each."""
    nh, nw = config.native_shape
    px, py = config.native_pitch_mm
    x = (np.arange(nw) + 0.5) * px - config.sensing_mm[0] / 2.0
    y = (np.arange(nh) + 0.5) * py - config.sensing_mm[1] / 2.0
    return np.meshgrid(x, y)

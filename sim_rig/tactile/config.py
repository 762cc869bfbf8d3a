"""Configuration of the simulated GelSight Mini: gel, geometry, optics, markers, noise.

`default_config()` is setup A, tuned against the real TactEx frames; `setup_b()` is a clearly
different sensor (softer gel, other lighting, smaller darker markers, more noise) for fine-tuning data.
"""

from __future__ import annotations

from collections.abc import Callable

from pydantic import BaseModel, ConfigDict, Field

RGB = tuple[float, float, float]


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class Light(_Frozen):
    """A directional light grazing the gel. Image-plane azimuth: 0° = +column (right), 90° = +row (down)."""

    colour: RGB = Field(description="grey levels added per unit change of n·L, per RGB channel")
    azimuth_deg: float
    elevation_deg: float = Field(gt=0.0, lt=90.0)


class Background(_Frozen):
    """Look of the undeformed gel: tint anchors (RGB) blended smoothly, a dark rounded rim, vignetting."""

    centre: RGB
    top: RGB
    bottom: RGB
    left: RGB
    right: RGB
    top_left: RGB
    top_right: RGB
    bottom_left: RGB
    bottom_right: RGB
    rim: RGB = Field(description="colour outside the gel window (the housing)")
    blend_width: float = Field(0.35, gt=0.0, description="width of the tint blending, in half-frame units")
    window_half: float = Field(0.995, gt=0.0, le=1.0, description="gel window half-size, in half-frame units")
    corner_radius: float = Field(0.16, ge=0.0, description="rounded window corners, in half-frame units")
    rim_softness_px: float = Field(3.0, gt=0.0)
    edge_glow: RGB = Field((0.0, 0.0, 0.0), description="light the window's edge adds (the gel's rim catches the LEDs)")
    edge_glow_px: float = Field(8.0, gt=0.0, description="how far the edge glow reaches into the window")
    vignetting: float = Field(0.1, ge=0.0, lt=1.0, description="relative darkening at the frame corners")


class MarkerGrid(_Frozen):
    columns: int = 9
    rows: int = 7
    spacing_mm: float = 1.33
    radius_mm: float = 0.21
    contrast: float = Field(0.72, gt=0.0, le=1.0, description="fraction of light a marker absorbs at its centre")
    edge_px: float = Field(2.2, gt=0.0, description="width of the anti-aliased, optically blurred edge")
    jitter_mm: float = Field(0.015, ge=0.0, description="per-sensor irregularity of marker positions")
    radius_jitter: float = Field(0.06, ge=0.0, description="per-sensor relative spread of marker radii")
    dilation_gain: float = Field(description="outward marker motion per unit imprint slope (kernel r·exp(−λr²))")
    dilation_sigma_mm: float = Field(gt=0.0, description="width of the dilation kernel")


class GelSightConfig(_Frozen):
    gel_young_mpa: float = Field(0.43, gt=0.0)
    gel_poisson: float = Field(0.5, ge=0.0, le=0.5)
    gel_thickness_mm: float = Field(3.0, gt=0.0)
    sensing_mm: tuple[float, float] = Field((18.6, 14.3), description="(width, height) of the sensing area")
    native_shape: tuple[int, int] = Field((240, 320), description="(rows, columns) of gap maps and depth maps")
    output_shape: tuple[int, int] = (512, 512)
    lights: tuple[Light, Light, Light]
    background: Background
    markers: MarkerGrid
    noise_sigma: RGB = Field(description="camera noise per channel, grey levels at output resolution")
    noise_channel_correlation: float = Field(0.2, ge=0.0, le=1.0, description="share of the noise common to RGB")
    noise_blur_px: float = Field(0.6, ge=0.0, description="spatial correlation (Gaussian σ) of the noise")

    @property
    def native_pitch_mm(self) -> tuple[float, float]:
        """(x, y) size of one native pixel in mm."""
        return self.sensing_mm[0] / self.native_shape[1], self.sensing_mm[1] / self.native_shape[0]

    @property
    def output_pitch_mm(self) -> tuple[float, float]:
        """(x, y) size of one output pixel in mm (the output is stretched to a square, like TactEx's 512×512)."""
        return self.sensing_mm[0] / self.output_shape[1], self.sensing_mm[1] / self.output_shape[0]


def default_config() -> GelSightConfig:
    """Setup A: a GelSight Mini as on the TactEx rig (look and behaviour tuned to its recorded frames)."""
    return GelSightConfig(
        lights=(
            Light(colour=(30.0, 8.0, 12.0), azimuth_deg=90.0, elevation_deg=35.0),
            Light(colour=(6.0, 28.0, 12.0), azimuth_deg=210.0, elevation_deg=35.0),
            Light(colour=(8.0, 14.0, 32.0), azimuth_deg=330.0, elevation_deg=35.0),
        ),
        background=Background(
            centre=(114.0, 89.0, 108.0),
            top=(50.0, 81.0, 90.0),
            bottom=(72.0, 71.0, 66.0),
            left=(44.0, 86.0, 70.0),
            right=(44.0, 64.0, 70.0),
            top_left=(32.0, 72.0, 59.0),
            top_right=(30.0, 55.0, 57.0),
            bottom_left=(40.0, 64.0, 43.0),
            bottom_right=(39.0, 46.0, 43.0),
            rim=(22.0, 30.0, 18.0),
            edge_glow=(4.0, 22.0, 10.0),
        ),
        markers=MarkerGrid(dilation_gain=0.6, dilation_sigma_mm=3.0),
        noise_sigma=(1.2, 0.9, 1.6),
    )


def setup_b() -> GelSightConfig:
    """Setup B: a different sensor build for fine-tuning data: softer, thicker gel, warmer lighting
    from other directions, smaller and darker (higher-contrast) markers, more vignetting and noise."""
    return GelSightConfig(
        gel_young_mpa=0.25,
        gel_thickness_mm=3.5,
        lights=(
            Light(colour=(48.0, 26.0, 9.0), azimuth_deg=0.0, elevation_deg=30.0),
            Light(colour=(12.0, 44.0, 32.0), azimuth_deg=120.0, elevation_deg=40.0),
            Light(colour=(18.0, 12.0, 44.0), azimuth_deg=240.0, elevation_deg=30.0),
        ),
        background=Background(
            centre=(120.0, 104.0, 80.0),
            top=(96.0, 92.0, 62.0),
            bottom=(78.0, 96.0, 100.0),
            left=(112.0, 82.0, 58.0),
            right=(70.0, 100.0, 96.0),
            top_left=(88.0, 70.0, 46.0),
            top_right=(62.0, 78.0, 70.0),
            bottom_left=(80.0, 72.0, 60.0),
            bottom_right=(52.0, 80.0, 84.0),
            rim=(18.0, 16.0, 14.0),
            corner_radius=0.3,
            vignetting=0.22,
        ),
        markers=MarkerGrid(radius_mm=0.18, contrast=0.85, edge_px=1.6, jitter_mm=0.025, dilation_gain=0.5,
                           dilation_sigma_mm=2.5),
        noise_sigma=(2.0, 1.8, 2.4),
        noise_channel_correlation=0.4,
    )


# The two sensor builds by name: A for the pretraining datasets, B the arm's own sensor (fine-tuning
# data, fruit, and the rig's live GelSight), as TactEx pretrained on another lab's sensor.
SETUPS: dict[str, Callable[[], GelSightConfig]] = {"A": default_config, "B": setup_b}

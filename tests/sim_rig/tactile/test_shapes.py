"""Analytic gap maps."""

from __future__ import annotations

import numpy as np
import pytest

from sim_rig.tactile import default_config
from sim_rig.tactile.shapes import Box, Cylinder, Ellipsoid, Sphere, gap_map

CFG = default_config()


def test_sphere_apex_and_footprint() -> None:
    gap = gap_map(Sphere(5.0), 1.0, CFG)
    assert gap.shape == CFG.native_shape and gap.dtype == np.float32
    assert gap.min() == pytest.approx(-1.0, abs=0.01)
    assert np.isinf(gap[0, 0])  # 11 mm from the centre: beyond the 5 mm sphere


def test_cylinder_is_constant_along_its_axis() -> None:
    gap = gap_map(Cylinder(18.0), 1.0, CFG)  # axis along x
    np.testing.assert_allclose(gap, np.repeat(gap[:, :1], gap.shape[1], axis=1))


def test_box_face_and_edge() -> None:
    assert np.all(gap_map(Box(), 0.5, CFG) == np.float32(-0.5))
    half = gap_map(Box((20.0, 40.0), centre_mm=(10.0, 0.0)), 0.5, CFG)  # edge through the pad centre
    assert np.isinf(half[:, : CFG.native_shape[1] // 2 - 1]).all()
    assert (half[:, CFG.native_shape[1] // 2 + 1 :] == np.float32(-0.5)).all()


def test_ellipsoid_with_equal_axes_is_a_sphere() -> None:
    np.testing.assert_allclose(gap_map(Ellipsoid((6.0, 6.0, 6.0)), 0.8, CFG), gap_map(Sphere(6.0), 0.8, CFG),
                               atol=1e-5)

# TactEx-like rubber calibration objects of known Shore 00.
name: reference_cubes
seed: 2
objects:
  - {kind: cube, shore00: 62, length_mm: 30, x: -0.24, y: -0.40}
  - {kind: cube, shore00: 70, length_mm: 30, x: -0.12, y: -0.40}
  - {kind: cube, shore00: 80, length_mm: 30, x: 0.00, y: -0.40}
  - {kind: sphere, shore00: 40, length_mm: 35, x: -0.18, y: -0.55}
  - {kind: cylinder, shore00: 88, length_mm: 30, width_mm: 30, x: -0.04, y: -0.56}

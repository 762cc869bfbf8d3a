# Sc3/Sc4-style: several named kinds, ripeness left to the seed.
name: fruit_market
seed: 3
objects:
  - {kind: lime, x: -0.25, y: -0.38}
  - {kind: lemon, x: -0.15, y: -0.40, yaw_deg: 45}
  - {kind: tomato, x: -0.03, y: -0.38}
  - {kind: kiwi, x: -0.24, y: -0.52, yaw_deg: 20}
  - {kind: avocado, ripeness: ripe, x: -0.10, y: -0.55, yaw_deg: 70}
  - {kind: mango, ripeness: unripe, x: 0.04, y: -0.52, yaw_deg: 100}

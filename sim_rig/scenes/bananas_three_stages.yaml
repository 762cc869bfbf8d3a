# Sc2-style: which banana is ripest? One banana per ripeness stage.
name: bananas_three_stages
seed: 1
objects:
  - {kind: banana, ripeness: unripe, x: -0.22, y: -0.42, yaw_deg: 10}
  - {kind: banana, ripeness: ripe, x: -0.08, y: -0.47, yaw_deg: 35}
  - {kind: banana, ripeness: overripe, x: 0.04, y: -0.55, yaw_deg: 80}

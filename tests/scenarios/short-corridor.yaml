# A straight 1.6 m corridor with the target 1.2 m ahead: short enough for CI (a1 reaches it
# in about 5 s), used by tests/test_baselines.py.
name: short-corridor
time_limit_s: 10
start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
target: {x: 1.2, y: 0.0, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
walls:
  - {from: [-0.6, -0.8], to: [-0.6, 0.8]}
  - {from: [-0.6, 0.8], to: [2.0, 0.8]}
  - {from: [-0.6, -0.8], to: [2.0, -0.8]}
  - {from: [2.0, -0.8], to: [2.0, 0.8]}

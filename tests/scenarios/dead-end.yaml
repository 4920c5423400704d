# A corridor 1.6 m wide ending in a wall 3 m ahead; the target lies beyond the wall, out of
# reach: for checking that an avoider turns round instead of hitting the end
# (evofql.baselines.flow_balance; tests/test_baselines.py).
name: dead-end
time_limit_s: 30
start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
target: {x: 5.0, y: 0.0, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
walls:
  - {from: [-0.6, -0.8], to: [-0.6, 0.8]}
  - {from: [-0.6, 0.8], to: [3.0, 0.8]}
  - {from: [-0.6, -0.8], to: [3.0, -0.8]}
  - {from: [3.0, -0.8], to: [3.0, 0.8]}

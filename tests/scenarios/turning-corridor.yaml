# A corridor 1.2 m wide that runs 2.5 m ahead of the start, then turns left for 2.4 m; the
# target lies near its closed end, so the start-target line crosses the inner corner. For the
# goal-seeking baselines (evofql.baselines.bug2, evofql.baselines.potential_field;
# tests/baselines/test_goal_seeking.py).
name: turning-corridor
time_limit_s: 60
start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
target: {x: 2.6, y: 2.4, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
walls:
  - {from: [-0.5, -0.6], to: [-0.5, 0.6]}
  - {from: [-0.5, 0.6], to: [2.0, 0.6]}
  - {from: [2.0, 0.6], to: [2.0, 3.0]}
  - {from: [-0.5, -0.6], to: [3.2, -0.6]}
  - {from: [3.2, -0.6], to: [3.2, 3.0]}
  - {from: [2.0, 3.0], to: [3.2, 3.0]}

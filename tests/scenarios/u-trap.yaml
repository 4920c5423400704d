# A U-shaped wall between the start and the target, open towards the start: the local
# minimum of a potential field. Its bottom is 2.2 m ahead, its arms 1.2 m long, 1.8 m apart;
# the target lies 1.8 m behind the bottom; nothing else on the floor. For the goal-seeking
# baselines (evofql.baselines.bug2, evofql.baselines.potential_field;
# tests/baselines/test_goal_seeking.py).
name: u-trap
time_limit_s: 90
start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
target: {x: 4.0, y: 0.0, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
walls:
  - {from: [2.2, -0.9], to: [2.2, 0.9]}
  - {from: [1.0, 0.9], to: [2.2, 0.9]}
  - {from: [1.0, -0.9], to: [2.2, -0.9]}

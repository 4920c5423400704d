# A closed room 2.5 m by 2.7 m with the start inside and the target 1.5 m outside its east
# wall; the only way out is a door 1.0 m wide in that wall, 0.3 m to 1.3 m to the right of
# the start-target line. For the goal-seeking baselines (evofql.baselines.bug2;
# tests/baselines/test_goal_seeking.py).
name: room-door
time_limit_s: 90
start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
target: {x: 3.0, y: 0.0, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
walls:
  - {from: [-1.0, -1.5], to: [-1.0, 1.2]}
  - {from: [-1.0, 1.2], to: [1.5, 1.2]}
  - {from: [-1.0, -1.5], to: [1.5, -1.5]}
  - {from: [1.5, 1.2], to: [1.5, -0.3]}
  - {from: [1.5, -1.3], to: [1.5, -1.5]}

# Scenario 1 of the paper (Section IV, Fig. 7): a corridor 1.6 m wide that curves
# left through 90 degrees, with the target at its end.
name: curve
description: A 1.6 m corridor curving left through 90 degrees; target at its end.
time_limit_s: 120
start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
target: {x: 4.0, y: 4.0, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
walls:
  - {from: [-0.6, -0.8], to: [-0.6, 0.8]}          # behind the start
  - {from: [-0.6, 0.8], to: [2.0, 0.8]}            # left (inner) wall
  - {arc: {center: [2.0, 2.0], radius: 1.2, start_deg: 270, end_deg: 360, pieces: 6}}
  - {from: [3.2, 2.0], to: [3.2, 4.7]}
  - {from: [-0.6, -0.8], to: [2.0, -0.8]}          # right (outer) wall
  - {arc: {center: [2.0, 2.0], radius: 2.8, start_deg: 270, end_deg: 360, pieces: 12}}
  - {from: [4.8, 2.0], to: [4.8, 4.7]}
  - {from: [3.2, 4.7], to: [4.8, 4.7]}             # beyond the target

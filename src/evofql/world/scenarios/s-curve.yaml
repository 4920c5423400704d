# Scenario 2 of the paper (Section IV, Fig. 7): a 1.6 m corridor with two consecutive
# turns, left then right, with the target at its end.
name: s-curve
description: A 1.6 m corridor turning left, then right; target at its end.
time_limit_s: 120
start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
target: {x: 6.0, y: 4.0, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
walls:
  - {from: [-0.6, -0.8], to: [-0.6, 0.8]}          # behind the start
  # left wall: inner side of the first turn, outer side of the second
  - {from: [-0.6, 0.8], to: [1.5, 0.8]}
  - {arc: {center: [1.5, 1.5], radius: 0.7, start_deg: 270, end_deg: 360, pieces: 4}}
  - {from: [2.2, 1.5], to: [2.2, 2.5]}
  - {arc: {center: [4.5, 2.5], radius: 2.3, start_deg: 180, end_deg: 90, pieces: 10}}
  - {from: [4.5, 4.8], to: [6.6, 4.8]}
  # right wall: outer side of the first turn, inner side of the second
  - {from: [-0.6, -0.8], to: [1.5, -0.8]}
  - {arc: {center: [1.5, 1.5], radius: 2.3, start_deg: 270, end_deg: 360, pieces: 10}}
  - {from: [3.8, 1.5], to: [3.8, 2.5]}
  - {arc: {center: [4.5, 2.5], radius: 0.7, start_deg: 180, end_deg: 90, pieces: 4}}
  - {from: [4.5, 3.2], to: [6.6, 3.2]}
  - {from: [6.6, 3.2], to: [6.6, 4.8]}             # beyond the target

# Scenario 3 of the paper (Section IV, Fig. 7): an open maze of 8 x 8 m with the target at
# a fixed, arbitrary place. As in the paper, an attempt succeeds when the robot gets within
# 10 % of its initial distance to the target.
name: maze
description: An open 8 x 8 m maze; success within 10 % of the initial target distance.
time_limit_s: 120
start: {x: 1.0, y: 1.2, yaw_deg: 0.0}
target: {x: 6.8, y: 6.6, radius: 0.3}
success: {rule: fraction, fraction: 0.1}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
walls:
  - {from: [0.0, 0.0], to: [8.0, 0.0]}             # outer boundary
  - {from: [8.0, 0.0], to: [8.0, 8.0]}
  - {from: [8.0, 8.0], to: [0.0, 8.0]}
  - {from: [0.0, 8.0], to: [0.0, 0.0]}
  - {from: [0.0, 2.6], to: [5.4, 2.6]}             # first inner wall, gap on the right
  - {from: [4.0, 0.0], to: [4.0, 1.0]}             # a stub in the first hall
  - {from: [2.6, 5.2], to: [8.0, 5.2]}             # second inner wall, gap on the left
  - {center: [6.4, 3.9], size: [0.6, 0.6]}         # a pillar in the middle hall
  - {center: [4.2, 6.6], size: [0.5, 0.5], yaw_deg: 45}   # a pillar in the top hall

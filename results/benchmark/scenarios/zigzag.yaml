# Held out: never used to choose or tune anything (see heldout/README.md).
# A 1.6 m corridor with square corners, turning right, then left, then right; target at
# its end. The shipped corridors turn left first and round their corners with arcs.
name: zigzag
description: A 1.6 m corridor with three square corners, right, left, right.
time_limit_s: 150
start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
target: {x: 6.0, y: -5.6, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
walls:
  - {from: [-0.6, -0.8], to: [-0.6, 0.8]}          # behind the start
  # outer side of the first corner (north, then east)
  - {from: [-0.6, 0.8], to: [3.0, 0.8]}
  - {from: [3.0, 0.8], to: [3.0, -2.0]}
  # inner side of the first corner
  - {from: [-0.6, -0.8], to: [1.4, -0.8]}
  - {from: [1.4, -0.8], to: [1.4, -3.6]}
  # second corner (left, towards +x): outer side is the west wall, inner the east one
  - {from: [1.4, -3.6], to: [4.6, -3.6]}
  - {from: [3.0, -2.0], to: [6.2, -2.0]}
  # third corner (right, towards -y)
  - {from: [6.2, -2.0], to: [6.2, -6.2]}
  - {from: [4.6, -3.6], to: [4.6, -6.2]}
  - {from: [4.6, -6.2], to: [6.2, -6.2]}           # beyond the target

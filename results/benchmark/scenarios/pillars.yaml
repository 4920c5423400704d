# Held out: never used to choose or tune anything (see heldout/README.md).
# A 7 x 5 m room with staggered square pillars between the start and the target, which
# lies off to the right of the start's heading: several routes, none a corridor.
name: pillars
description: A 7 x 5 m room of staggered pillars; target across the room, to the right.
time_limit_s: 120
start: {x: 0.8, y: 3.8, yaw_deg: 0.0}
target: {x: 6.0, y: 1.0, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
walls:
  - {from: [0.0, 0.0], to: [7.0, 0.0]}             # outer boundary
  - {from: [7.0, 0.0], to: [7.0, 5.0]}
  - {from: [7.0, 5.0], to: [0.0, 5.0]}
  - {from: [0.0, 5.0], to: [0.0, 0.0]}
  - {center: [2.2, 3.6], size: [0.5, 0.5]}         # first column of pillars
  - {center: [2.2, 1.4], size: [0.5, 0.5]}
  - {center: [3.6, 2.5], size: [0.6, 0.6], yaw_deg: 45}   # middle
  - {center: [5.0, 3.8], size: [0.5, 0.5]}         # last column
  - {center: [5.0, 1.6], size: [0.5, 0.5]}
  - {from: [3.2, 4.2], to: [4.2, 4.2]}             # a short wall along the top

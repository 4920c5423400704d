# A generated layout (evofql.world.layouts): family corridor, seed 2000003, split test, draw 0.
# `evofql generate corridor --seed 2000003 --out DIR` writes this file again.
# Shortest path 6.26 m = 32 s at a1's 0.195 m/s = 27% of the 120 s limit (rule: at most 40%).
# Greedy descent of the distance to the target reaches the goal from 75% of the free space;
# from the start it sticks before the goal (a trap).
name: corridor-2000003
description: A corridor 1.82 m wide with 2 turns (0 left, 2 right; 2 rounded), 0 dead ends straight ahead at a turn and 1 side branch.
time_limit_s: 120.0
start: {x: 0.0, y: -0.6, yaw_deg: 270.0, jitter: {xy_m: 0.1, yaw_deg: 10.0}}
target: {x: -3.86, y: 0.0, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
generated: {family: corridor, seed: 2000003, split: test, draw: 0, shortest_path_m: 6.257452397315401, time_share: 0.2674124956117693, greedy_share: 0.7488692232055064, start_trapped: true}
walls:
  - {from: [0.91, 0.0], to: [0.91, -2.01], texture: checker}
  - {arc: {center: [-0.91, -2.01], radius: 1.82, start_deg: 0.0, end_deg: -90.0, pieces: 6}}
  - {from: [-0.91, -3.83], to: [-1.495, -3.83]}
  - {from: [-1.495, -3.83], to: [-1.495, -4.76]}
  - {from: [-1.495, -4.76], to: [-2.685, -4.76], texture: checker}
  - {from: [-2.685, -4.76], to: [-2.685, -3.83], texture: checker}
  - {from: [-2.685, -3.83], to: [-2.95, -3.83]}
  - {arc: {center: [-2.95, -2.01], radius: 1.82, start_deg: 270.0, end_deg: 180.0, pieces: 6}, texture: checker}
  - {from: [-4.77, -2.01], to: [-4.77, 0.6]}
  - {from: [-0.91, 0.0], to: [-0.91, -2.01], texture: checker}
  - {from: [-0.91, -2.01], to: [-2.95, -2.01]}
  - {from: [-2.95, -2.01], to: [-2.95, 0.6]}
  - {from: [0.91, 0.0], to: [-0.91, 0.0]}
  - {from: [-4.77, 0.6], to: [-2.95, 0.6]}

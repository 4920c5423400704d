# A generated layout (evofql.world.layouts): family corridor, seed 2000002, split test, draw 0.
# `evofql generate corridor --seed 2000002 --out DIR` writes this file again.
# Shortest path 6.83 m = 35 s at a1's 0.195 m/s = 29% of the 120 s limit (rule: at most 40%).
# Greedy descent of the distance to the target reaches the goal from 58% of the free space;
# from the start it sticks before the goal (a trap).
name: corridor-2000002
description: A corridor 1.80 m wide with 2 turns (1 left, 1 right; 2 rounded), 0 dead ends straight ahead at a turn and 1 side branch.
time_limit_s: 120.0
start: {x: 0.6, y: 0.0, yaw_deg: 0.0, jitter: {xy_m: 0.1, yaw_deg: 10.0}}
target: {x: 5.93, y: 3.96, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
generated: {family: corridor, seed: 2000002, split: test, draw: 0, shortest_path_m: 6.826386638814116, time_share: 0.29172592473564596, greedy_share: 0.5846184262554369, start_trapped: true}
walls:
  - {from: [0.0, 0.9], to: [1.75, 0.9], texture: checker}
  - {from: [1.75, 0.9], to: [1.75, 3.06]}
  - {arc: {center: [3.55, 3.06], radius: 1.8, start_deg: 180.0, end_deg: 90.0, pieces: 6}, texture: checker}
  - {from: [3.55, 4.86], to: [6.53, 4.86]}
  - {from: [0.0, -0.9], to: [1.75, -0.9], texture: checker}
  - {arc: {center: [1.75, 0.9], radius: 1.8, start_deg: 270.0, end_deg: 360.0, pieces: 6}, texture: checker}
  - {from: [3.55, 0.9], to: [3.55, 1.32]}
  - {from: [3.55, 1.32], to: [4.38, 1.32]}
  - {from: [4.38, 1.32], to: [4.38, 2.38], texture: checker}
  - {from: [4.38, 2.38], to: [3.55, 2.38], texture: checker}
  - {from: [3.55, 2.38], to: [3.55, 3.06]}
  - {from: [3.55, 3.06], to: [6.53, 3.06]}
  - {from: [0.0, 0.9], to: [0.0, -0.9], texture: checker}
  - {from: [6.53, 4.86], to: [6.53, 3.06], texture: checker}

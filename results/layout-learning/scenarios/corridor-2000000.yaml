# A generated layout (evofql.world.layouts): family corridor, seed 2000000, split test, draw 0.
# `evofql generate corridor --seed 2000000 --out DIR` writes this file again.
# Shortest path 5.23 m = 27 s at a1's 0.195 m/s = 22% of the 120 s limit (rule: at most 40%).
# Greedy descent of the distance to the target reaches the goal from 100% of the free space;
# from the start it reaches the goal.
name: corridor-2000000
description: A corridor 1.32 m wide with 2 turns (1 left, 1 right; 2 rounded), 0 dead ends straight ahead at a turn and 2 side branches.
time_limit_s: 120.0
start: {x: 0.6, y: 0.0, yaw_deg: 0.0, jitter: {xy_m: 0.1, yaw_deg: 10.0}}
target: {x: 4.38, y: 3.24, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
generated: {family: corridor, seed: 2000000, split: test, draw: 0, shortest_path_m: 5.229543455071577, time_share: 0.22348476303724688, greedy_share: 1.0, start_trapped: false}
walls:
  - {from: [0.0, 0.66], to: [1.54, 0.66]}
  - {from: [1.54, 0.66], to: [1.54, 0.905]}
  - {from: [1.54, 0.905], to: [0.49, 0.905], texture: checker}
  - {from: [0.49, 0.905], to: [0.49, 1.975], texture: checker}
  - {from: [0.49, 1.975], to: [1.54, 1.975], texture: checker}
  - {from: [1.54, 1.975], to: [1.54, 2.58]}
  - {arc: {center: [2.86, 2.58], radius: 1.32, start_deg: 180.0, end_deg: 90.0, pieces: 6}}
  - {from: [2.86, 3.9], to: [4.98, 3.9]}
  - {from: [0.0, -0.66], to: [0.27, -0.66], texture: checker}
  - {from: [0.27, -0.66], to: [0.27, -1.73]}
  - {from: [0.27, -1.73], to: [1.31, -1.73], texture: checker}
  - {from: [1.31, -1.73], to: [1.31, -0.66], texture: checker}
  - {from: [1.31, -0.66], to: [1.54, -0.66]}
  - {arc: {center: [1.54, 0.66], radius: 1.32, start_deg: 270.0, end_deg: 360.0, pieces: 6}, texture: checker}
  - {from: [2.86, 0.66], to: [2.86, 2.58], texture: checker}
  - {from: [2.86, 2.58], to: [4.98, 2.58]}
  - {from: [0.0, 0.66], to: [0.0, -0.66], texture: checker}
  - {from: [4.98, 3.9], to: [4.98, 2.58], texture: checker}

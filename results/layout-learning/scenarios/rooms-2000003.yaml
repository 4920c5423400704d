# A generated layout (evofql.world.layouts): family rooms, seed 2000003, split test, draw 0.
# `evofql generate rooms --seed 2000003 --out DIR` writes this file again.
# Shortest path 6.11 m = 31 s at a1's 0.195 m/s = 26% of the 120 s limit (rule: at most 40%).
# Greedy descent of the distance to the target reaches the goal from 38% of the free space;
# from the start it sticks before the goal (a trap).
name: rooms-2000003
description: 3 rooms in a 8.73 x 3.27 m hall, joined by 2 doors off the straight way.
time_limit_s: 120.0
start: {x: 1.28, y: 7.45, yaw_deg: 6.0, jitter: {xy_m: 0.1, yaw_deg: 10.0}}
target: {x: 2.62, y: 2.18, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
generated: {family: rooms, seed: 2000003, split: test, draw: 0, shortest_path_m: 6.107163449559362, time_share: 0.2609898910068103, greedy_share: 0.3775992438563327, start_trapped: true}
walls:
  - {from: [0.0, 8.73], to: [0.0, 0.0]}
  - {from: [0.0, 0.0], to: [3.27, 0.0]}
  - {from: [3.27, 0.0], to: [3.27, 8.73]}
  - {from: [3.27, 8.73], to: [0.0, 8.73]}
  - {from: [0.0, 6.25], to: [1.87, 6.25]}
  - {from: [3.15, 6.25], to: [3.27, 6.25]}
  - {from: [0.0, 3.03], to: [0.52, 3.03], texture: checker}
  - {from: [1.62, 3.03], to: [3.27, 3.03], texture: checker}

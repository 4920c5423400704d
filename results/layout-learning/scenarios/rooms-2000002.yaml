# A generated layout (evofql.world.layouts): family rooms, seed 2000002, split test, draw 0.
# `evofql generate rooms --seed 2000002 --out DIR` writes this file again.
# Shortest path 7.67 m = 39 s at a1's 0.195 m/s = 33% of the 120 s limit (rule: at most 40%).
# Greedy descent of the distance to the target reaches the goal from 37% of the free space;
# from the start it sticks before the goal (a trap).
name: rooms-2000002
description: 3 rooms in a 9.03 x 2.79 m hall, joined by 2 doors off the straight way.
time_limit_s: 120.0
start: {x: 8.33, y: 2.06, yaw_deg: 213.0, jitter: {xy_m: 0.1, yaw_deg: 10.0}}
target: {x: 0.87, y: 0.73, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
generated: {family: rooms, seed: 2000002, split: test, draw: 0, shortest_path_m: 7.67375916255099, time_share: 0.3279384257500423, greedy_share: 0.37386394932525474, start_trapped: true}
walls:
  - {from: [9.03, 0.0], to: [0.0, 0.0]}
  - {from: [0.0, 0.0], to: [0.0, 2.79]}
  - {from: [0.0, 2.79], to: [9.03, 2.79]}
  - {from: [9.03, 2.79], to: [9.03, 0.0]}
  - {from: [5.62, 0.0], to: [5.62, 0.1], texture: checker}
  - {from: [5.62, 1.32], to: [5.62, 2.79], texture: checker}
  - {from: [3.06, 0.0], to: [3.06, 1.445], texture: checker}
  - {from: [3.06, 2.615], to: [3.06, 2.79], texture: checker}

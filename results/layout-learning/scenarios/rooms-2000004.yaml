# A generated layout (evofql.world.layouts): family rooms, seed 2000004, split test, draw 0.
# `evofql generate rooms --seed 2000004 --out DIR` writes this file again.
# Shortest path 4.05 m = 21 s at a1's 0.195 m/s = 17% of the 120 s limit (rule: at most 40%).
# Greedy descent of the distance to the target reaches the goal from 62% of the free space;
# from the start it sticks before the goal (a trap).
name: rooms-2000004
description: 2 rooms in a 5.62 x 3.34 m hall, joined by 1 door off the straight way.
time_limit_s: 120.0
start: {x: 2.53, y: 4.84, yaw_deg: 213.0, jitter: {xy_m: 0.1, yaw_deg: 10.0}}
target: {x: 1.81, y: 0.8, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
generated: {family: rooms, seed: 2000004, split: test, draw: 0, shortest_path_m: 4.045912193311259, time_share: 0.17290223048338713, greedy_share: 0.6189338235294117, start_trapped: true}
walls:
  - {from: [3.34, 5.62], to: [3.34, 0.0]}
  - {from: [3.34, 0.0], to: [0.0, 0.0], texture: checker}
  - {from: [0.0, 0.0], to: [0.0, 5.62]}
  - {from: [0.0, 5.62], to: [3.34, 5.62]}
  - {from: [3.34, 2.94], to: [1.79, 2.94], texture: checker}
  - {from: [0.69, 2.94], to: [0.0, 2.94]}

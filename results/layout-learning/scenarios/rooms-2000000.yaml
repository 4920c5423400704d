# A generated layout (evofql.world.layouts): family rooms, seed 2000000, split test, draw 1.
# `evofql generate rooms --seed 2000000 --out DIR` writes this file again.
# Shortest path 5.76 m = 30 s at a1's 0.195 m/s = 25% of the 120 s limit (rule: at most 40%).
# Greedy descent of the distance to the target reaches the goal from 29% of the free space;
# from the start it sticks before the goal (a trap).
name: rooms-2000000
description: 3 rooms in a 9.90 x 3.29 m hall, joined by 2 doors off the straight way.
time_limit_s: 120.0
start: {x: 2.81, y: 2.14, yaw_deg: 206.0, jitter: {xy_m: 0.1, yaw_deg: 10.0}}
target: {x: 8.14, y: 1.91, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
generated: {family: rooms, seed: 2000000, split: test, draw: 1, shortest_path_m: 5.7646669077765385, time_share: 0.24635328665711703, greedy_share: 0.2866046796771227, start_trapped: true}
walls:
  - {from: [0.0, 3.29], to: [9.9, 3.29]}
  - {from: [9.9, 3.29], to: [9.9, 0.0]}
  - {from: [9.9, 0.0], to: [0.0, 0.0]}
  - {from: [0.0, 0.0], to: [0.0, 3.29]}
  - {from: [3.6, 3.29], to: [3.6, 1.845], texture: checker}
  - {from: [3.6, 0.635], to: [3.6, 0.0]}
  - {from: [7.13, 3.29], to: [7.13, 1.165], texture: checker}
  - {from: [7.13, 0.115], to: [7.13, 0.0]}

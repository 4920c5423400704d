# A generated layout (evofql.world.layouts): family rooms, seed 2000001, split test, draw 0.
# `evofql generate rooms --seed 2000001 --out DIR` writes this file again.
# Shortest path 4.47 m = 23 s at a1's 0.195 m/s = 19% of the 120 s limit (rule: at most 40%).
# Greedy descent of the distance to the target reaches the goal from 61% of the free space;
# from the start it sticks before the goal (a trap).
name: rooms-2000001
description: 4 rooms in a 5.61 x 6.18 m hall, joined by 4 doors off the straight way, in a loop.
time_limit_s: 120.0
start: {x: 1.44, y: 1.39, yaw_deg: 183.0, jitter: {xy_m: 0.1, yaw_deg: 10.0}}
target: {x: 3.88, y: 4.58, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
generated: {family: rooms, seed: 2000001, split: test, draw: 0, shortest_path_m: 4.470729330112259, time_share: 0.19105680897915633, greedy_share: 0.6051917861294072, start_trapped: true}
walls:
  - {from: [0.0, 0.0], to: [5.61, 0.0]}
  - {from: [5.61, 0.0], to: [5.61, 6.18]}
  - {from: [5.61, 6.18], to: [0.0, 6.18], texture: checker}
  - {from: [0.0, 6.18], to: [0.0, 0.0], texture: checker}
  - {from: [2.45, 0.0], to: [2.45, 0.465]}
  - {from: [2.45, 1.475], to: [2.45, 2.76], texture: checker}
  - {from: [2.45, 2.76], to: [2.45, 3.8]}
  - {from: [2.45, 5.04], to: [2.45, 6.18], texture: checker}
  - {from: [0.0, 2.76], to: [0.15, 2.76]}
  - {from: [1.33, 2.76], to: [2.45, 2.76], texture: checker}
  - {from: [2.45, 2.76], to: [2.75, 2.76], texture: checker}
  - {from: [3.87, 2.76], to: [5.61, 2.76], texture: checker}

# A generated layout (evofql.world.layouts): family maze, seed 2000000, split test, draw 0.
# `evofql generate maze --seed 2000000 --out DIR` writes this file again.
# Shortest path 6.71 m = 34 s at a1's 0.195 m/s = 29% of the 120 s limit (rule: at most 40%).
# Greedy descent of the distance to the target reaches the goal from 25% of the free space;
# from the start it sticks before the goal (a trap).
name: maze-2000000
description: A 7 x 5 maze of 1.21 m cells with 5 loops and 1 dead end; the target 7 cells from the start.
time_limit_s: 120.0
start: {x: 7.865, y: 0.65, yaw_deg: 90.0, jitter: {xy_m: 0.1, yaw_deg: 10.0}}
target: {x: 5.445, y: 4.235, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
generated: {family: maze, seed: 2000000, split: test, draw: 0, shortest_path_m: 6.707362192715386, time_share: 0.28663940994510195, greedy_share: 0.2536259397068874, start_trapped: true}
walls:
  - {from: [0.0, 0.0], to: [8.47, 0.0], texture: checker}
  - {from: [8.47, 0.0], to: [8.47, 6.05], texture: checker}
  - {from: [8.47, 6.05], to: [0.0, 6.05], texture: checker}
  - {from: [0.0, 6.05], to: [0.0, 0.0]}
  - {from: [1.21, 1.21], to: [2.42, 1.21]}
  - {from: [1.21, 2.42], to: [2.42, 2.42]}
  - {from: [6.05, 2.42], to: [7.26, 2.42]}
  - {from: [0.0, 3.63], to: [1.21, 3.63], texture: checker}
  - {from: [4.84, 3.63], to: [6.05, 3.63]}
  - {from: [3.63, 4.84], to: [4.84, 4.84]}
  - {from: [6.05, 4.84], to: [7.26, 4.84]}
  - {from: [2.42, 2.42], to: [2.42, 3.63]}
  - {from: [2.42, 4.84], to: [2.42, 6.05], texture: checker}
  - {from: [3.63, 1.21], to: [3.63, 4.84]}
  - {from: [4.84, 1.21], to: [4.84, 3.63], texture: checker}
  - {from: [4.84, 4.84], to: [4.84, 6.05]}
  - {from: [6.05, 0.0], to: [6.05, 2.42]}
  - {from: [7.26, 2.42], to: [7.26, 4.84], texture: checker}

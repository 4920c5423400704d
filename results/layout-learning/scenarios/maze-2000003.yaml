# A generated layout (evofql.world.layouts): family maze, seed 2000003, split test, draw 0.
# `evofql generate maze --seed 2000003 --out DIR` writes this file again.
# Shortest path 6.68 m = 34 s at a1's 0.195 m/s = 29% of the 120 s limit (rule: at most 40%).
# Greedy descent of the distance to the target reaches the goal from 58% of the free space;
# from the start it sticks before the goal (a trap).
name: maze-2000003
description: A 6 x 7 maze of 1.21 m cells with 9 loops and 3 dead ends; the target 7 cells from the start.
time_limit_s: 120.0
start: {x: 6.61, y: 7.865, yaw_deg: 180.0, jitter: {xy_m: 0.1, yaw_deg: 10.0}}
target: {x: 1.815, y: 6.655, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
generated: {family: maze, seed: 2000003, split: test, draw: 0, shortest_path_m: 6.676322673176127, time_share: 0.2853129347511166, greedy_share: 0.57595396729255, start_trapped: true}
walls:
  - {from: [0.0, 0.0], to: [7.26, 0.0]}
  - {from: [7.26, 0.0], to: [7.26, 8.47], texture: checker}
  - {from: [7.26, 8.47], to: [0.0, 8.47]}
  - {from: [0.0, 8.47], to: [0.0, 0.0]}
  - {from: [2.42, 2.42], to: [3.63, 2.42], texture: checker}
  - {from: [4.84, 2.42], to: [6.05, 2.42]}
  - {from: [0.0, 3.63], to: [1.21, 3.63]}
  - {from: [3.63, 3.63], to: [4.84, 3.63], texture: checker}
  - {from: [6.05, 3.63], to: [7.26, 3.63]}
  - {from: [2.42, 4.84], to: [3.63, 4.84]}
  - {from: [2.42, 6.05], to: [6.05, 6.05]}
  - {from: [1.21, 7.26], to: [2.42, 7.26], texture: checker}
  - {from: [3.63, 7.26], to: [7.26, 7.26], texture: checker}
  - {from: [1.21, 1.21], to: [1.21, 2.42]}
  - {from: [2.42, 0.0], to: [2.42, 1.21], texture: checker}
  - {from: [2.42, 4.84], to: [2.42, 7.26], texture: checker}
  - {from: [3.63, 1.21], to: [3.63, 2.42]}
  - {from: [4.84, 2.42], to: [4.84, 4.84]}
  - {from: [6.05, 0.0], to: [6.05, 1.21]}

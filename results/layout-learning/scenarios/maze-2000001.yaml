# A generated layout (evofql.world.layouts): family maze, seed 2000001, split test, draw 0.
# `evofql generate maze --seed 2000001 --out DIR` writes this file again.
# Shortest path 5.31 m = 27 s at a1's 0.195 m/s = 23% of the 120 s limit (rule: at most 40%).
# Greedy descent of the distance to the target reaches the goal from 45% of the free space;
# from the start it sticks before the goal (a trap).
name: maze-2000001
description: A 7 x 6 maze of 1.10 m cells with 12 loops and 1 dead end; the target 7 cells from the start.
time_limit_s: 120.0
start: {x: 0.595, y: 6.05, yaw_deg: 0.0, jitter: {xy_m: 0.1, yaw_deg: 10.0}}
target: {x: 4.95, y: 2.75, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
generated: {family: maze, seed: 2000001, split: test, draw: 0, shortest_path_m: 5.312375113916711, time_share: 0.22702457751780816, greedy_share: 0.4466792070612068, start_trapped: true}
walls:
  - {from: [0.0, 0.0], to: [7.7, 0.0], texture: checker}
  - {from: [7.7, 0.0], to: [7.7, 6.6], texture: checker}
  - {from: [7.7, 6.6], to: [0.0, 6.6], texture: checker}
  - {from: [0.0, 6.6], to: [0.0, 0.0]}
  - {from: [3.3, 1.1], to: [4.4, 1.1], texture: checker}
  - {from: [1.1, 2.2], to: [2.2, 2.2], texture: checker}
  - {from: [4.4, 2.2], to: [7.7, 2.2]}
  - {from: [4.4, 3.3], to: [5.5, 3.3], texture: checker}
  - {from: [2.2, 4.4], to: [3.3, 4.4], texture: checker}
  - {from: [6.6, 4.4], to: [7.7, 4.4]}
  - {from: [5.5, 5.5], to: [6.6, 5.5], texture: checker}
  - {from: [1.1, 1.1], to: [1.1, 2.2]}
  - {from: [1.1, 3.3], to: [1.1, 4.4], texture: checker}
  - {from: [2.2, 2.2], to: [2.2, 3.3]}
  - {from: [2.2, 5.5], to: [2.2, 6.6]}
  - {from: [3.3, 4.4], to: [3.3, 5.5], texture: checker}
  - {from: [4.4, 3.3], to: [4.4, 5.5]}
  - {from: [5.5, 4.4], to: [5.5, 5.5]}
  - {from: [6.6, 0.0], to: [6.6, 1.1], texture: checker}

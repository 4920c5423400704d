# A generated layout (evofql.world.layouts): family pillars, seed 2000003, split test, draw 0.
# `evofql generate pillars --seed 2000003 --out DIR` writes this file again.
# Shortest path 6.00 m = 31 s at a1's 0.195 m/s = 26% of the 120 s limit (rule: at most 40%).
# Greedy descent of the distance to the target reaches the goal from 70% of the free space;
# from the start it sticks before the goal (a trap).
name: pillars-2000003
description: A 6.73 x 5.73 m hall with 1 pillar and 3 short walls, each passable on every side.
time_limit_s: 120.0
start: {x: 5.93, y: 4.13, yaw_deg: 212.0, jitter: {xy_m: 0.1, yaw_deg: 10.0}}
target: {x: 0.8, y: 0.93, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
generated: {family: pillars, seed: 2000003, split: test, draw: 0, shortest_path_m: 5.9967357107346135, time_share: 0.2562707568690006, greedy_share: 0.7007741501178054, start_trapped: true}
walls:
  - {from: [6.73, 5.73], to: [0.0, 5.73]}
  - {from: [0.0, 5.73], to: [0.0, 0.0]}
  - {from: [0.0, 0.0], to: [6.73, 0.0], texture: checker}
  - {from: [6.73, 0.0], to: [6.73, 5.73]}
  - {center: [2.86, 2.21], size: [1.19, 0.1], yaw_deg: 311.0}
  - {center: [4.84, 2.16], size: [1.49, 0.1], yaw_deg: 342.0, texture: checker}
  - {center: [2.26, 3.83], size: [1.58, 0.1], yaw_deg: 207.0}
  - {center: [1.91, 1.37], size: [0.41, 0.41], yaw_deg: 181.0}

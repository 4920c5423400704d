# A generated layout (evofql.world.layouts): family pillars, seed 2000000, split test, draw 0.
# `evofql generate pillars --seed 2000000 --out DIR` writes this file again.
# Shortest path 5.68 m = 29 s at a1's 0.195 m/s = 24% of the 120 s limit (rule: at most 40%).
# Greedy descent of the distance to the target reaches the goal from 54% of the free space;
# from the start it sticks before the goal (a trap).
name: pillars-2000000
description: A 7.15 x 6.69 m hall with 4 pillars and 3 short walls, each passable on every side.
time_limit_s: 120.0
start: {x: 6.35, y: 1.53, yaw_deg: 166.0, jitter: {xy_m: 0.1, yaw_deg: 10.0}}
target: {x: 0.8, y: 2.87, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
generated: {family: pillars, seed: 2000000, split: test, draw: 0, shortest_path_m: 5.6773365215643405, time_share: 0.24262121887027097, greedy_share: 0.5408689748811948, start_trapped: true}
walls:
  - {from: [7.15, 6.69], to: [0.0, 6.69], texture: checker}
  - {from: [0.0, 6.69], to: [0.0, 0.0]}
  - {from: [0.0, 0.0], to: [7.15, 0.0]}
  - {from: [7.15, 0.0], to: [7.15, 6.69], texture: checker}
  - {center: [3.44, 2.23], size: [1.28, 0.1], yaw_deg: 261.0, texture: checker}
  - {center: [2.04, 3.46], size: [1.0, 0.1], yaw_deg: 330.0, texture: checker}
  - {center: [5.25, 2.3], size: [1.13, 0.1], yaw_deg: 307.0}
  - {center: [5.87, 4.13], size: [0.31, 0.54], yaw_deg: 265.0, texture: checker}
  - {center: [2.62, 4.9], size: [0.45, 0.41], yaw_deg: 340.0}
  - {center: [2.13, 1.36], size: [0.35, 0.54], yaw_deg: 280.0}
  - {center: [4.22, 5.09], size: [0.47, 0.54], yaw_deg: 285.0, texture: checker}

# A generated layout (evofql.world.layouts): family pillars, seed 2000002, split test, draw 0.
# `evofql generate pillars --seed 2000002 --out DIR` writes this file again.
# Shortest path 6.12 m = 31 s at a1's 0.195 m/s = 26% of the 120 s limit (rule: at most 40%).
# Greedy descent of the distance to the target reaches the goal from 42% of the free space;
# from the start it sticks before the goal (a trap).
name: pillars-2000002
description: A 7.63 x 6.12 m hall with 5 pillars and 2 short walls, each passable on every side.
time_limit_s: 120.0
start: {x: 1.71, y: 0.8, yaw_deg: 82.0, jitter: {xy_m: 0.1, yaw_deg: 10.0}}
target: {x: 2.54, y: 6.83, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
generated: {family: pillars, seed: 2000002, split: test, draw: 0, shortest_path_m: 6.118070279677249, time_share: 0.2614559948580021, greedy_share: 0.42084562438544737, start_trapped: true}
walls:
  - {from: [0.0, 0.0], to: [0.0, 7.63], texture: checker}
  - {from: [0.0, 7.63], to: [6.12, 7.63], texture: checker}
  - {from: [6.12, 7.63], to: [6.12, 0.0], texture: checker}
  - {from: [6.12, 0.0], to: [0.0, 0.0], texture: checker}
  - {center: [2.16, 4.04], size: [0.9, 0.1], yaw_deg: 4.0}
  - {center: [1.98, 5.45], size: [1.79, 0.1], yaw_deg: 350.0, texture: checker}
  - {center: [3.98, 1.32], size: [0.3, 0.31], yaw_deg: 28.0}
  - {center: [4.29, 6.31], size: [0.3, 0.31], yaw_deg: 279.0}
  - {center: [2.51, 2.38], size: [0.39, 0.53], yaw_deg: 27.0}
  - {center: [3.83, 4.6], size: [0.47, 0.55], yaw_deg: 319.0}
  - {center: [4.54, 3.0], size: [0.56, 0.59], yaw_deg: 292.0, texture: checker}

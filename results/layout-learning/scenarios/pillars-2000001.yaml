# A generated layout (evofql.world.layouts): family pillars, seed 2000001, split test, draw 0.
# `evofql generate pillars --seed 2000001 --out DIR` writes this file again.
# Shortest path 6.88 m = 35 s at a1's 0.195 m/s = 29% of the 120 s limit (rule: at most 40%).
# Greedy descent of the distance to the target reaches the goal from 42% of the free space;
# from the start it sticks before the goal (a trap).
name: pillars-2000001
description: A 7.68 x 6.84 m hall with 7 pillars and 1 short wall, each passable on every side.
time_limit_s: 120.0
start: {x: 6.88, y: 4.76, yaw_deg: 207.0, jitter: {xy_m: 0.1, yaw_deg: 10.0}}
target: {x: 0.8, y: 1.71, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
generated: {family: pillars, seed: 2000001, split: test, draw: 0, shortest_path_m: 6.884651753659965, time_share: 0.2942158869085455, greedy_share: 0.4171142804223004, start_trapped: true}
walls:
  - {from: [7.68, 6.84], to: [0.0, 6.84]}
  - {from: [0.0, 6.84], to: [0.0, 0.0]}
  - {from: [0.0, 0.0], to: [7.68, 0.0]}
  - {from: [7.68, 0.0], to: [7.68, 6.84], texture: checker}
  - {center: [3.06, 2.84], size: [1.52, 0.1], yaw_deg: 304.0, texture: checker}
  - {center: [1.5, 4.34], size: [0.34, 0.34], yaw_deg: 306.0, texture: checker}
  - {center: [1.38, 2.91], size: [0.54, 0.56], yaw_deg: 277.0, texture: checker}
  - {center: [4.8, 3.0], size: [0.54, 0.34], yaw_deg: 208.0, texture: checker}
  - {center: [4.96, 4.62], size: [0.34, 0.56], yaw_deg: 316.0, texture: checker}
  - {center: [2.07, 1.64], size: [0.36, 0.43], yaw_deg: 290.0, texture: checker}
  - {center: [2.78, 5.3], size: [0.38, 0.53], yaw_deg: 235.0, texture: checker}
  - {center: [6.18, 3.97], size: [0.33, 0.39], yaw_deg: 279.0}

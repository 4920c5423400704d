# A generated layout (evofql.world.layouts): family pillars, seed 2000004, split test, draw 0.
# `evofql generate pillars --seed 2000004 --out DIR` writes this file again.
# Shortest path 6.85 m = 35 s at a1's 0.195 m/s = 29% of the 120 s limit (rule: at most 40%).
# Greedy descent of the distance to the target reaches the goal from 96% of the free space;
# from the start it reaches the goal.
name: pillars-2000004
description: A 7.90 x 6.27 m hall with 6 pillars and 1 short wall, each passable on every side.
time_limit_s: 120.0
start: {x: 0.84, y: 7.1, yaw_deg: 295.0, jitter: {xy_m: 0.1, yaw_deg: 10.0}}
target: {x: 3.79, y: 0.8, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
generated: {family: pillars, seed: 2000004, split: test, draw: 0, shortest_path_m: 6.8483578267153185, time_share: 0.2926648643895435, greedy_share: 0.9580749354005168, start_trapped: false}
walls:
  - {from: [0.0, 7.9], to: [0.0, 0.0], texture: checker}
  - {from: [0.0, 0.0], to: [6.27, 0.0]}
  - {from: [6.27, 0.0], to: [6.27, 7.9]}
  - {from: [6.27, 7.9], to: [0.0, 7.9], texture: checker}
  - {center: [2.35, 3.87], size: [1.29, 0.1], yaw_deg: 45.0, texture: checker}
  - {center: [4.89, 5.44], size: [0.47, 0.52], yaw_deg: 351.0, texture: checker}
  - {center: [4.52, 2.6], size: [0.47, 0.37], yaw_deg: 2.0, texture: checker}
  - {center: [1.59, 5.37], size: [0.53, 0.4], yaw_deg: 70.0, texture: checker}
  - {center: [3.74, 6.55], size: [0.54, 0.45], yaw_deg: 36.0, texture: checker}
  - {center: [1.31, 1.53], size: [0.32, 0.33], yaw_deg: 43.0, texture: checker}
  - {center: [2.75, 2.31], size: [0.37, 0.31], yaw_deg: 317.0, texture: checker}

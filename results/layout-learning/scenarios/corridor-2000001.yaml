# A generated layout (evofql.world.layouts): family corridor, seed 2000001, split test, draw 0.
# `evofql generate corridor --seed 2000001 --out DIR` writes this file again.
# Shortest path 5.43 m = 28 s at a1's 0.195 m/s = 23% of the 120 s limit (rule: at most 40%).
# Greedy descent of the distance to the target reaches the goal from 100% of the free space;
# from the start it reaches the goal.
name: corridor-2000001
description: A corridor 1.60 m wide with 2 turns (1 left, 1 right; 1 rounded), 0 dead ends straight ahead at a turn and 2 side branches.
time_limit_s: 120.0
start: {x: -0.6, y: 0.0, yaw_deg: 180.0, jitter: {xy_m: 0.1, yaw_deg: 10.0}}
target: {x: -5.66, y: 2.36, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
generated: {family: corridor, seed: 2000001, split: test, draw: 0, shortest_path_m: 5.432354363571654, time_share: 0.2321518958791305, greedy_share: 1.0, start_trapped: false}
walls:
  - {from: [0.0, -0.8], to: [-2.94, -0.8]}
  - {arc: {center: [-2.94, 0.8], radius: 1.6, start_deg: 270.0, end_deg: 180.0, pieces: 6}}
  - {from: [-4.54, 0.8], to: [-4.54, 1.56], texture: checker}
  - {from: [-4.54, 1.56], to: [-4.75, 1.56]}
  - {from: [-4.75, 1.56], to: [-4.75, 0.66], texture: checker}
  - {from: [-4.75, 0.66], to: [-6.05, 0.66], texture: checker}
  - {from: [-6.05, 0.66], to: [-6.05, 1.56]}
  - {from: [-6.05, 1.56], to: [-6.26, 1.56]}
  - {from: [0.0, 0.8], to: [-2.94, 0.8], texture: checker}
  - {from: [-2.94, 0.8], to: [-2.94, 3.16], texture: checker}
  - {from: [-2.94, 3.16], to: [-4.985, 3.16]}
  - {from: [-4.985, 3.16], to: [-4.985, 4.55]}
  - {from: [-4.985, 4.55], to: [-6.075, 4.55]}
  - {from: [-6.075, 4.55], to: [-6.075, 3.16]}
  - {from: [-6.075, 3.16], to: [-6.26, 3.16], texture: checker}
  - {from: [0.0, -0.8], to: [0.0, 0.8]}
  - {from: [-6.26, 1.56], to: [-6.26, 3.16]}

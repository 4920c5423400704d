# A generated layout (evofql.world.layouts): family corridor, seed 2000004, split test, draw 0.
# `evofql generate corridor --seed 2000004 --out DIR` writes this file again.
# Shortest path 6.42 m = 33 s at a1's 0.195 m/s = 27% of the 120 s limit (rule: at most 40%).
# Greedy descent of the distance to the target reaches the goal from 61% of the free space;
# from the start it sticks before the goal (a trap).
name: corridor-2000004
description: A corridor 1.35 m wide with 3 turns (1 left, 2 right; 0 rounded), 1 dead end straight ahead at a turn and 1 side branch.
time_limit_s: 120.0
start: {x: 0.6, y: 0.0, yaw_deg: 0.0, jitter: {xy_m: 0.1, yaw_deg: 10.0}}
target: {x: 0.685, y: -5.055, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
generated: {family: corridor, seed: 2000004, split: test, draw: 0, shortest_path_m: 6.419148734162217, time_share: 0.2743225954770178, greedy_share: 0.6100974756310922, start_trapped: true}
walls:
  - {from: [0.0, 0.675], to: [3.3, 0.675], texture: checker}
  - {from: [3.3, 0.675], to: [3.3, -4.435], texture: checker}
  - {from: [3.3, -4.435], to: [1.95, -4.435]}
  - {from: [1.95, -4.435], to: [1.95, -3.365]}
  - {from: [1.95, -3.365], to: [1.36, -3.365]}
  - {from: [1.36, -3.365], to: [1.36, -5.655]}
  - {from: [0.0, -0.675], to: [0.305, -0.675]}
  - {from: [0.305, -0.675], to: [0.305, -1.515]}
  - {from: [0.305, -1.515], to: [1.475, -1.515], texture: checker}
  - {from: [1.475, -1.515], to: [1.475, -0.675], texture: checker}
  - {from: [1.475, -0.675], to: [1.95, -0.675], texture: checker}
  - {from: [1.95, -0.675], to: [1.95, -2.015], texture: checker}
  - {from: [1.95, -2.015], to: [0.01, -2.015], texture: checker}
  - {from: [0.01, -2.015], to: [0.01, -5.655]}
  - {from: [0.0, 0.675], to: [0.0, -0.675]}
  - {from: [1.36, -5.655], to: [0.01, -5.655]}

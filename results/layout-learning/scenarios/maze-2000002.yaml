# A generated layout (evofql.world.layouts): family maze, seed 2000002, split test, draw 0.
# `evofql generate maze --seed 2000002 --out DIR` writes this file again.
# Shortest path 4.83 m = 25 s at a1's 0.195 m/s = 21% of the 120 s limit (rule: at most 40%).
# Greedy descent of the distance to the target reaches the goal from 45% of the free space;
# from the start it sticks before the goal (a trap).
name: maze-2000002
description: A 6 x 6 maze of 1.26 m cells with 6 loops and 4 dead ends; the target 6 cells from the start.
time_limit_s: 120.0
start: {x: 0.63, y: 0.675, yaw_deg: 90.0, jitter: {xy_m: 0.1, yaw_deg: 10.0}}
target: {x: 4.41, y: 1.89, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
generated: {family: maze, seed: 2000002, split: test, draw: 0, shortest_path_m: 4.827773914968095, time_share: 0.2063151245712861, greedy_share: 0.4488199329432647, start_trapped: true}
walls:
  - {from: [0.0, 0.0], to: [7.56, 0.0], texture: checker}
  - {from: [7.56, 0.0], to: [7.56, 7.56], texture: checker}
  - {from: [7.56, 7.56], to: [0.0, 7.56]}
  - {from: [0.0, 7.56], to: [0.0, 0.0], texture: checker}
  - {from: [1.26, 1.26], to: [5.04, 1.26]}
  - {from: [1.26, 2.52], to: [2.52, 2.52], texture: checker}
  - {from: [2.52, 3.78], to: [3.78, 3.78], texture: checker}
  - {from: [1.26, 5.04], to: [2.52, 5.04]}
  - {from: [5.04, 5.04], to: [6.3, 5.04], texture: checker}
  - {from: [1.26, 6.3], to: [2.52, 6.3]}
  - {from: [1.26, 0.0], to: [1.26, 1.26]}
  - {from: [1.26, 2.52], to: [1.26, 5.04]}
  - {from: [2.52, 6.3], to: [2.52, 7.56]}
  - {from: [3.78, 1.26], to: [3.78, 2.52]}
  - {from: [3.78, 3.78], to: [3.78, 5.04]}
  - {from: [5.04, 2.52], to: [5.04, 3.78], texture: checker}
  - {from: [5.04, 5.04], to: [5.04, 6.3]}
  - {from: [6.3, 2.52], to: [6.3, 5.04]}
  - {from: [6.3, 6.3], to: [6.3, 7.56]}

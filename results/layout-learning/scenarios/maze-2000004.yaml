# A generated layout (evofql.world.layouts): family maze, seed 2000004, split test, draw 0.
# `evofql generate maze --seed 2000004 --out DIR` writes this file again.
# Shortest path 5.61 m = 29 s at a1's 0.195 m/s = 24% of the 120 s limit (rule: at most 40%).
# Greedy descent of the distance to the target reaches the goal from 17% of the free space;
# from the start it sticks before the goal (a trap).
name: maze-2000004
description: A 7 x 6 maze of 1.11 m cells with 6 loops and 4 dead ends; the target 7 cells from the start.
time_limit_s: 120.0
start: {x: 0.555, y: 6.06, yaw_deg: 270.0, jitter: {xy_m: 0.1, yaw_deg: 10.0}}
target: {x: 6.105, y: 6.105, radius: 0.3}
success: {rule: disc}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
generated: {family: maze, seed: 2000004, split: test, draw: 0, shortest_path_m: 5.608455296262115, time_share: 0.23967757676333823, greedy_share: 0.17274577332498434, start_trapped: true}
walls:
  - {from: [0.0, 0.0], to: [7.77, 0.0], texture: checker}
  - {from: [7.77, 0.0], to: [7.77, 6.66], texture: checker}
  - {from: [7.77, 6.66], to: [0.0, 6.66], texture: checker}
  - {from: [0.0, 6.66], to: [0.0, 0.0]}
  - {from: [0.0, 1.11], to: [1.11, 1.11]}
  - {from: [1.11, 2.22], to: [2.22, 2.22], texture: checker}
  - {from: [3.33, 2.22], to: [5.55, 2.22], texture: checker}
  - {from: [6.66, 2.22], to: [7.77, 2.22], texture: checker}
  - {from: [4.44, 3.33], to: [6.66, 3.33]}
  - {from: [2.22, 4.44], to: [5.55, 4.44]}
  - {from: [1.11, 5.55], to: [3.33, 5.55], texture: checker}
  - {from: [1.11, 3.33], to: [1.11, 5.55]}
  - {from: [2.22, 0.0], to: [2.22, 2.22], texture: checker}
  - {from: [3.33, 2.22], to: [3.33, 3.33], texture: checker}
  - {from: [4.44, 3.33], to: [4.44, 4.44], texture: checker}
  - {from: [4.44, 5.55], to: [4.44, 6.66], texture: checker}
  - {from: [5.55, 1.11], to: [5.55, 2.22]}
  - {from: [5.55, 4.44], to: [5.55, 5.55]}
  - {from: [6.66, 2.22], to: [6.66, 3.33], texture: checker}
  - {from: [6.66, 4.44], to: [6.66, 6.66]}

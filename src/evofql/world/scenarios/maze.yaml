# Scenario 3 of the paper (Section IV, Fig. 7): an open maze of 8 x 8 m with the target at
# a fixed, arbitrary place. As in the paper, an attempt succeeds when the robot gets within
# 10 % of its initial distance to the target (here 0.75 m; the 0.3 m disc is drawn inside).
#
# Redesigned to meet the reach rule. The first maze was three halls joined by gaps at alternate
# ends: its shortest path was 13.3 m (68 s at a1's 0.195 m/s, 57 % of the 120 s limit) and a
# greedy descent of the straight-line distance to the target reached the goal from only 20 %
# of the free space, so R1's progress term led into the second inner wall; a stub in the
# first hall also clipped a robot driving straight from the start. This one is open:
# free-standing walls and pillars with several routes (left of the bay, between the bay and
# the right-hand wall, right of that wall). A bay opens towards the start, so from the start
# the straight-line distance leads into the bay's corner, and a robot must first leave it.
#
# Figures (`evofql view maze`; evofql.world.scenario_checks, 5 cm grid, 0.19 m clearance):
#   shortest path 7.59 m = 39 s at a1 speed = 32 % of the 120 s limit (rule: at most 40 %)
#   greedy descent reaches the goal from 63 % of the free space (rule: at least 50 %)
#   a robot driving straight from the start runs 6.76 m and meets the east wall head-on.
# curve (6.14 m, 26 %, 100 %) and s-curve (7.28 m, 31 %, 100 %) are easier on both figures.
name: maze
description: An open 8 x 8 m maze; success within 10 % of the initial target distance.
time_limit_s: 120
start: {x: 1.0, y: 1.0, yaw_deg: 0.0}
target: {x: 6.2, y: 6.4, radius: 0.3}
success: {rule: fraction, fraction: 0.1}
wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}
walls:
  - {from: [0.0, 0.0], to: [8.0, 0.0]}             # outer boundary
  - {from: [8.0, 0.0], to: [8.0, 8.0]}
  - {from: [8.0, 8.0], to: [0.0, 8.0]}
  - {from: [0.0, 8.0], to: [0.0, 0.0]}
  - {from: [2.4, 4.6], to: [4.6, 4.6]}             # the bay: open towards the start
  - {from: [4.6, 4.6], to: [4.6, 2.4]}
  - {from: [1.4, 2.2], to: [3.0, 2.2]}             # a wall across the way to the bay
  - {from: [6.2, 1.6], to: [6.2, 3.6]}             # the right-hand wall, passable both sides
  - {from: [2.0, 6.4], to: [4.2, 6.4]}             # the top wall, left of the target
  - {center: [6.4, 5.0], size: [0.5, 0.5], yaw_deg: 30}   # a pillar below the target
  - {center: [1.4, 4.2], size: [0.4, 0.4]}         # a pillar left of the bay

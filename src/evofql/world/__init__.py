"""The world the robot lives in: the robot, the scenarios as data, and their geometry.

- :mod:`~evofql.world.geodesic`: Any-angle shortest paths on an occupancy grid: Lazy Theta*,
  compiled with numba;
- :mod:`~evofql.world.metrics`: Per-run navigation metrics beyond the paper's: success rate and
  SPL;
- :mod:`~evofql.world.robot`: The Pioneer P3-DX as the paper uses it (Section II.A, Fig. 1a),
  and its four actions;
- :mod:`~evofql.world.scenario`: Scenarios as data: walls, the robot's start, the target, the
  success rule, the time limit;
- :mod:`~evofql.world.scenario_checks`: Whether a scenario leaves room for learning: the reach
  rule and the greedy-descent share.
"""

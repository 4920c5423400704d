"""Policies that need no learning, and a scripted drive.

- :mod:`~evofql.baselines.braitenberg`: Braitenberg sonar avoidance, as in the stock CoppeliaSim
  Pioneer P3-DX demo script;
- :mod:`~evofql.baselines.bug2`: Bug2 (Lumelsky & Stepanov 1987), on the sonars and the
  odometry;
- :mod:`~evofql.baselines.floors`: The floors of a comparison: policies that do not look at all;
- :mod:`~evofql.baselines.flow_balance`: Flow balance: the centring response of bees and of
  "divergent stereo" robots, no learning;
- :mod:`~evofql.baselines.goal_seeking`: What the goal-seeking baselines share: the goal in
  the odometry frame, the sonars' echoes as points, a steering angle as an action;
- :mod:`~evofql.baselines.potential_field`: An artificial potential field (Khatib 1986) on
  the sonars and the target's bearing;
- :mod:`~evofql.baselines.registry`: The baselines that need no learning, by name: does learning
  beat them?;
- :mod:`~evofql.baselines.scripted`: A policy that plays a fixed sequence of actions and
  perceives every frame;
- :mod:`~evofql.baselines.wall_following`: Boundary following with the sonars, the wall on
  the left: Bug2's second behaviour.
"""

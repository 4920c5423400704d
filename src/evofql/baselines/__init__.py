"""Policies that need no learning, and a scripted drive.

- :mod:`~evofql.baselines.braitenberg`: Braitenberg sonar avoidance, as in the stock CoppeliaSim
  Pioneer P3-DX demo script;
- :mod:`~evofql.baselines.floors`: The floors of a comparison: policies that do not look at all;
- :mod:`~evofql.baselines.flow_balance`: Flow balance: the centring response of bees and of
  "divergent stereo" robots, no learning;
- :mod:`~evofql.baselines.registry`: The baselines that need no learning, by name: does learning
  beat them?;
- :mod:`~evofql.baselines.scripted`: A policy that plays a fixed sequence of actions and
  perceives every frame.
"""

"""The environment: the Gymnasium env, its settings, the rewards, and the one control loop.

- :mod:`~evofql.environment.features`: Flow features as a Gymnasium observation, for other
  learners (Section V's proposal of "the optical flow as input for another machine learning
  model such as [proximal] policy optimization"), and the downsampled camera image that an
  image-based learner sees instead;
- :mod:`~evofql.environment.navigation_env`: The Gymnasium environment: a P3-DX that must reach
  a target without hitting a wall;
- :mod:`~evofql.environment.perceiving`: The perception as a policy sees it: each new frame with
  the motion that led to it;
- :mod:`~evofql.environment.rewards`: Rewards: R0 of the earlier work [31] and R1 of Table II
  (Section III.A);
- :mod:`~evofql.environment.rollout`: The one control loop: a policy drives the robot in the
  environment, attempt after attempt;
- :mod:`~evofql.environment.settings`: The settings of the environment a run drives in, whatever
  its learner: the scenario, the reward, the simulator, the time limit, the camera, d_l and the
  drive.
"""

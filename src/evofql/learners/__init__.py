"""One package per learner, each with its agent, settings, checkpoint and run.

- :mod:`~evofql.learners.fql`: The paper's learner: evolutionary fuzzy Q-learning over optical
  flow (Sections II–III);
- :mod:`~evofql.learners.ppo`: Stable-Baselines3 PPO on the same environment, attempts and files
  (Section V's proposal);
- :mod:`~evofql.learners.preset_names`: The names of the presets of a training run, in a module
  that imports nothing, so that the command line can offer them without loading the training
  code (the perception).
"""

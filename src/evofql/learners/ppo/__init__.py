"""Stable-Baselines3 PPO on the same environment, attempts and files (Section V's proposal).

- :mod:`~evofql.learners.ppo.agent`: Stable-Baselines3's PPO as a policy of
  :func:`evofql.environment.rollout.rollout`;
- :mod:`~evofql.learners.ppo.checkpoint`: A PPO run's checkpoint, ``ppo-checkpoint.zip``: what
  ``evofql train --learner ppo --resume`` continues from, bit for bit;
- :mod:`~evofql.learners.ppo.config`: Every setting of a PPO run: the environment's (as a FQL
  run's) and PPO's own;
- :mod:`~evofql.learners.ppo.run`: A PPO training run: attempts of
  :class:`~evofql.learners.ppo.agent.PPOAgent` through
  :func:`evofql.environment.rollout.rollout`, writing the same run directory as a FQL run.
"""

"""Learners other than the paper's FQL, run through the same rollout loop and run directory.

- :mod:`evofql.learners.ppo_config`: the settings of a PPO run (no optional dependency);
- :mod:`evofql.learners.ppo_run`: a PPO training run writing a
  :class:`~evofql.training.run_dir.RunDir` (needs the ``rl`` extra);
- :mod:`evofql.learners.ppo_cli`: ``evofql train --learner ppo``.

The policy itself is :class:`evofql.agents.ppo.PPOAgent`.
"""

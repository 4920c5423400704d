"""The paper's learner: evolutionary fuzzy Q-learning over optical flow (Sections II–III).

- :mod:`~evofql.learners.fql.actors`: Many actors, one learner: ``evofql train --actors N``
  (rounds of N attempts from one shared table, their updates summed);
- :mod:`~evofql.learners.fql.agent`: The paper's navigator as a policy: flow perception and the
  fuzzy Q-learning controller;
- :mod:`~evofql.learners.fql.checkpoint`: A FQL run's checkpoint, checked part by part so that a
  damaged one is refused at load, not deep in a resumed run: the settings
  (:meth:`~evofql.learners.fql.config.TrainConfig.from_dict`), the controller's Q-table and
  pending step, the evolution's archive and trigger, the random streams' states, and the
  attempts done with the lengths of the append-only files, each of the types and shapes the
  run needs;
- :mod:`~evofql.learners.fql.config`: Every setting of a FQL training run, :class:`TrainConfig`;
- :mod:`~evofql.learners.fql.ingredients`: The ingredients of our navigator, the ``evofql``
  preset: each one change of a :class:`~evofql.learners.fql.config.TrainConfig`, applied to the
  ``paper`` preset;
- :mod:`~evofql.learners.fql.presets`: The three presets of a FQL run, as
  :class:`~evofql.learners.fql.config.TrainConfig` values;
- :mod:`~evofql.learners.fql.run`: A training run: attempts (episodes) of the FQL agent, with
  the evolutionary correction between them (Sections III.A–III.B, Fig. 2), checkpointed after
  every attempt.
"""

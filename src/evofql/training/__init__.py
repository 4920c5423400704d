"""What every learner's training run shares: the run directory and its files, the attempts'
loop and summary, checkpoint checks, the settings loader, progress and provenance.

- :mod:`~evofql.training.attempt_progress`: A progress line for training runs: the attempt, the
  last outcome, the best distance so far and the successes, readable in 80 columns;
- :mod:`~evofql.training.attempt_run`: What every learner's training run shares: its attempts
  through the one control loop, their rows of ``attempts.csv``, the trajectory of the attempt in
  progress, the environment built from the run's
  :class:`~evofql.environment.settings.EnvSettings`, and the summary of ``summary.json``
  (:class:`RunSummary`). The FQL run (:class:`~evofql.learners.fql.run.TrainingRun`) and the PPO
  run (:class:`~evofql.learners.ppo.run.PPOTrainingRun`) add their learner and their files;
- :mod:`~evofql.training.checkpoint_checks`: The checks of a checkpoint's content, so that a
  damaged one is refused at load, not deep in a resumed run;
- :mod:`~evofql.training.files`: The files of a training run: atomic writes, the Q-table format,
  the checkpoint;
- :mod:`~evofql.training.provenance`: Where a result came from: the package, its commit, and the
  libraries that compute it;
- :mod:`~evofql.training.run_dir`: The run directory: the one place that knows where a training
  run's files are and how they are read and written;
- :mod:`~evofql.training.settings_loader`: The one checked loader of settings read from a file:
  a settings dataclass from a mapping (a run's ``config.json``, a checkpoint's settings, a
  ``--config`` file, ``--set`` and the flags of ``evofql train``), every value checked against
  the dataclass's annotations first, and the key of a bad one named in a :class:`SettingsError`.
"""

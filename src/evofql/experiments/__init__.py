"""Running experiments: plans, jobs, executors (process pool or Dask) and workers; exports.

- :mod:`~evofql.experiments.ablation`: The ablation that chooses the ``evofql`` preset: which
  training runs it needs, and where;
- :mod:`~evofql.experiments.batch_progress`: Progress of a batch of jobs: runs done, running,
  left and failed, and the time left;
- :mod:`~evofql.experiments.evaluations`: Greedy evaluation of trained runs, one or many: what
  ``evofql evaluate RUN_DIR ...`` does;
- :mod:`~evofql.experiments.executor`: Run jobs on a local process pool or a Dask cluster,
  through the same code path;
- :mod:`~evofql.experiments.export`: Results as data: a reproduction's or an ablation's compact
  files, copied into the repository's ``results/<name>/``, and copied back to resume the
  experiment;
- :mod:`~evofql.experiments.jobs`: The training runs behind Tables III, IV and V (Section IV),
  and where each one lives;
- :mod:`~evofql.experiments.learner_runs`: Where the learner runs are: a directory of runs laid
  out as;
- :mod:`~evofql.experiments.own_process`: Call a function in a fresh Python process of its own,
  and die with the caller;
- :mod:`~evofql.experiments.reproduction`: A whole reproduction: plan the jobs and run them with
  progress (its tables are written by :mod:`evofql.report.reproduction`);
- :mod:`~evofql.experiments.scenario_files`: Scenario files in a reproduction, beside the
  paper's scenarios: ``evofql reproduce --scenarios heldout/zigzag.yaml``, so that a navigator
  is judged on layouts it was not chosen on;
- :mod:`~evofql.experiments.wall_time`: How long an experiment's runs took on the machine that
  ran them (so that the results state the whole experiment's wall time), measured from the run
  directories' own files;
- :mod:`~evofql.experiments.worker`: The function a worker runs for one job: one training run,
  single-threaded, never raising.
"""

"""The paper's experiments (Section IV, Tables III–V) over many seeds.

- :mod:`~evofql.experiments.jobs`: which training runs each table needs, and where they live;
- :mod:`~evofql.experiments.worker`: the picklable function that does one run in a worker;
- :mod:`~evofql.experiments.executor`: runs jobs on a process pool or a Dask cluster, with
  dependencies (Table V starts from Table III's Q-tables), resumption and progress;
- :mod:`~evofql.experiments.tables`: per-cell statistics over seeds, the paper's values, the
  tables as CSV and Markdown, and the paper's claims checked against ours;
- :mod:`~evofql.experiments.frechet`: the discrete Fréchet distance (distinct solutions);
- :mod:`~evofql.experiments.failure_modes`: the failure modes of Fig. 9 found in the runs.
"""

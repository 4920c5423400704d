"""The paper's experiments (Section IV, Tables III–V) over many seeds.

- :mod:`~evofql.experiments.jobs`: which training runs each table needs, and where they live;
- :mod:`~evofql.experiments.worker`: the picklable function that does one run in a worker;
- :mod:`~evofql.experiments.executor`: runs jobs on a process pool or a Dask cluster, with
  dependencies (Table V starts from Table III's Q-tables), resumption and progress;
- :mod:`~evofql.experiments.tables`: the tables built from the finished runs, cell by cell;
- :mod:`~evofql.experiments.cells`: the tables' typed rows and columns, with their labels;
- :mod:`~evofql.experiments.statistics`: a cell's statistics over seeds (median, bootstrap
  interval, first success);
- :mod:`~evofql.experiments.paper_values`: the paper's Tables III–V as data;
- :mod:`~evofql.experiments.claims`: the paper's claims checked against our tables;
- :mod:`~evofql.experiments.markdown_tables`, :mod:`~evofql.experiments.csv_tables`: the
  tables as Markdown and as one long CSV;
- :mod:`~evofql.experiments.frechet`: the discrete Fréchet distance (distinct solutions);
- :mod:`~evofql.experiments.failure_modes`: the failure modes of Fig. 9 found in the runs.
"""

"""The project's benchmarks (``evofql bench WHAT``): speed, flow accuracy, long runs.

- :mod:`~evofql.bench.actors`: ``evofql bench actors``: attempts per second with N actors
  against one robot;
- :mod:`~evofql.bench.env`: ``evofql bench env``: one control step of the embedded simulator,
  part by part;
- :mod:`~evofql.bench.flow`: ``evofql bench flow``: our Horn–Schunck against pyoptflow and
  OpenCV, in one run;
- :mod:`~evofql.bench.learners`: ``evofql bench learners``: milliseconds per training step of
  each learner, on the real loop;
- :mod:`~evofql.bench.page`: ``evofql bench page``: ``docs/speed.md`` from the benchmarks'
  JSON files;
- :mod:`~evofql.bench.perception`: ``evofql bench perception``: each flow method scored against
  the true image motion;
- :mod:`~evofql.bench.soak`: ``evofql bench soak``: a long training run in one process, watched
  for growth;
- :mod:`~evofql.bench.step`: ``evofql bench step``: the full control step of training, part by
  part, on the real loop;
- :mod:`~evofql.bench.sweep`: ``evofql bench sweep``: runs per hour of an experiment sweep on 1
  and on 2 workers;
- :mod:`~evofql.bench.training`: ``evofql bench training``: where the time of a real training
  run goes, against ``bench step``'s loop in the same process;
- :mod:`~evofql.bench.timing`: Timing helpers shared by the benchmarks: medians and spreads,
  printed as Rich tables.
"""

"""Frozen policies from jittered starts, and exact replays of recorded attempts.

- :mod:`~evofql.evaluation.episodes`: Greedy evaluation: a frozen policy driven from varied
  starts, with the navigation metrics;
- :mod:`~evofql.evaluation.guarded`: A baseline behind the navigator's sonar safety routine;
- :mod:`~evofql.evaluation.flow_snapshot`: One step's optical flow, estimated and true, side by
  side: what ``evofql view-flow`` draws;
- :mod:`~evofql.evaluation.replay`: Replay one attempt of a training run, exactly, from what the
  run directory recorded.
"""

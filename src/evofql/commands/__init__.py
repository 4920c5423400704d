"""The command line's subcommands, one module each (:mod:`evofql.cli`).

- :mod:`~evofql.commands.ablate`: ``evofql ablate``: the ablation that chooses the ``evofql``
  preset's ingredients;
- :mod:`~evofql.commands.bench`: ``evofql bench WHAT``: the project's benchmarks, one module
  each in :mod:`evofql.bench`;
- :mod:`~evofql.commands.evaluate`: ``evofql evaluate``: a frozen policy from jittered starts,
  with the navigation metrics;
- :mod:`~evofql.commands.export`: ``evofql export DIR results/NAME``: a reproduction's or an
  ablation's results as data;
- :mod:`~evofql.commands.replay`: ``evofql replay RUN_DIR --attempt N --out attempt-N.mp4``:
  watch one attempt of a run;
- :mod:`~evofql.commands.report`: ``evofql report DIR``: the HTML page of a reproduction
  (``evofql reproduce --out DIR``);
- :mod:`~evofql.commands.reproduce`: ``evofql reproduce``: the paper's experiments (Section IV,
  Tables III–V) over seeds;
- :mod:`~evofql.commands.results`: ``evofql results results --markdown docs/results.md``: the
  results document, generated from the experiments exported into ``results/`` (``evofql
  export``);
- :mod:`~evofql.commands.settings_flags`: Command-line flags generated from settings
  dataclasses, ``--config FILE`` and ``--set``;
- :mod:`~evofql.commands.train`: ``evofql train``: one training run of the evolutionary FQL
  controller;
- :mod:`~evofql.commands.view`: ``evofql view SCENARIO --out DIR``: look at what a scenario file
  builds, and whether it leaves room for learning (:mod:`evofql.world.scenario_checks`);
- :mod:`~evofql.commands.view_flow`: ``evofql view-flow``: the optical flow of one step,
  estimated and true, side by side (like Fig. 1b), with the region densities of each and the
  step's scores; and the memberships (Fig. 3).
"""

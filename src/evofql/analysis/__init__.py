"""Analyses of finished runs: statistics, Tables III–V, the claims, comparisons (no formatting).

- :mod:`~evofql.analysis.actors_comparison`: Two actors against one robot: the comparison of
  ``results/actors`` by the rule its ``README.md`` states;
- :mod:`~evofql.analysis.ablation_table`: The table of the ablation (``DIR/ablation.md`` of
  ``evofql ablate``), from its finished runs;
- :mod:`~evofql.analysis.cells`: The typed rows and columns of Tables III–V (Section IV): what a
  cell is, apart from how it is shown;
- :mod:`~evofql.analysis.claims`: The paper's three claims (Sections IV–V), each tested on one
  preset's tables;
- :mod:`~evofql.analysis.failure_modes`: The failure modes of Fig. 9 (Section V), found in the
  attempts of the runs;
- :mod:`~evofql.analysis.fidelity`: What the paper's own perception changes: the fidelity rows
  of Tables III–IV (preset ``paper``'s R1 models with the classic single-scale Horn–Schunck flow
  on the full 256² frame that the paper ran, Section III-A;
  :attr:`~evofql.experiments.jobs.PlanSettings.fidelity`) against the same preset's R1 rows with
  its own perception, on the same seeds, so that a reader sees what the paper's own perception
  gives;
- :mod:`~evofql.analysis.frechet`: Discrete Fréchet distance between trajectories, and distinct
  solutions (Table IV);
- :mod:`~evofql.analysis.learners_table`: The PPO comparison: PPO against the paper's method and
  our navigator, within 50 and within 500 attempts, from a directory of learner runs laid out
  as;
- :mod:`~evofql.analysis.navigator_targets`: The targets for our navigator (preset ``evofql``)
  against the paper's method (preset ``paper``), judged from a reproduction's runs of R1 with
  evolution from scratch (Section III's proposed model) on the same seeds, 50 attempts a run;
- :mod:`~evofql.analysis.paper_agreement`: The paper's numbers against ours, cell by cell:
  which of the values its text gives for Tables III and V the reproduction reproduces;
- :mod:`~evofql.analysis.paper_values`: The paper's Tables III–V (Section IV) as its text gives
  them, keyed by typed cells;
- :mod:`~evofql.analysis.policy_comparison`: ``docs/results.md``'s comparison of every policy
  evaluated greedily: the baselines that need no learning beside the learners after training;
- :mod:`~evofql.analysis.statistics`: Statistics of a table cell over seeds (Section IV, Tables
  III–V);
- :mod:`~evofql.analysis.tables`: Tables III, IV and V of Section IV over seeds, beside the
  paper's values.
"""

"""Documents: the tables as Markdown and CSV, ``docs/results.md``, the HTML report.

- :mod:`~evofql.report.csv_tables`: Tables III–V as one long CSV (``DIR/tables/tables.csv`` of a
  reproduction): one line per table, preset, row, column and statistic, with the numbers apart
  and the cell's text;
- :mod:`~evofql.report.figures`: Figures of the report: learning curves with seed bands, the
  first successes of Table III and of the learners (Kaplan–Meier), successful trajectories (Fig.
  8), failure modes (Fig. 9), reward responses (Figs. 5–6), memberships (Fig. 3), a flow field
  (Fig. 1b). Each function writes one PNG and returns its path; figures are drawn on the Agg
  canvas directly (no pyplot state), except where an existing plot function is reused;
- :mod:`~evofql.report.learners_markdown`: The learners section of ``docs/results.md``: PPO
  against the paper's method and our navigator within 50 and within 500 attempts
  (:mod:`evofql.analysis.learners_table`), as Markdown;
- :mod:`~evofql.report.markdown_tables`: Tables III–V and the claims as Markdown
  (``DIR/tables/tables.md`` of a reproduction, and the tables and verdicts of
  ``docs/results.md``, :mod:`evofql.report.results_doc`);
- :mod:`~evofql.report.page`: ``DIR/report/index.html``: one self-contained page (images inlined
  as base64 PNG data URIs and videos as WebM ones, no scripts, no network) with the tables, the
  claims, the figures and the videos (:mod:`evofql.report.videos`); the PNGs and videos are also
  written beside it;
- :mod:`~evofql.report.provenance_section`: The report's provenance section: which versions made
  the reproduction and its runs;
- :mod:`~evofql.report.reproduction`: A whole reproduction, run and tabulated: :func:`reproduce`
  runs its jobs (:func:`evofql.experiments.reproduction.run_reproduction`), builds Tables III–V
  and tests the claims (:mod:`evofql.analysis`), and writes ``tables/tables.csv`` (every cell
  and statistic, long format) and ``tables/tables.md`` (the tables beside the paper's values and
  the claims tested);
- :mod:`~evofql.report.results_doc`: ``docs/results.md``, generated from the exported
  experiments in ``results/`` (:mod:`~evofql.experiments.export`) by ``evofql results results
  --markdown docs/results.md``;
- :mod:`~evofql.report.speed_markdown`: ``docs/speed.md``: the speed and scale figures,
  generated from the JSON files the benchmarks write into ``results/speed/``;
- :mod:`~evofql.report.videos`: The report's videos: the best run of each table cell, replayed.
"""

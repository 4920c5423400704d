"""``evofql export DIR results/NAME``: a reproduction's or an ablation's results as data.

Copies the plan, a reproduction's copies of its scenario files (``scenarios/``) and, per
finished run, ``config.json``, ``attempts.csv``, ``summary.json``, ``evolution.csv``,
``qtable.json`` and ``finished.json`` (no trajectories, attempt starts or checkpoints: a
few kilobytes a run; with ``--starts N ...`` those attempts' start records too), and a
navigator ablation's validation cells, from the ``--out``
directory of ``evofql reproduce`` or ``evofql ablate`` into ``results/NAME``
(:mod:`evofql.experiments.export`); rerun it as
runs finish, the runs already exported are kept. ``evofql results`` then generates
``docs/results.md`` from ``results/``, and ``evofql reproduce --from-results results/NAME``
resumes the experiment from the exported runs.

A directory of runs without a plan, laid out ``attempts-<B>/<learner>/<scenario>/seed-<NN>``
(runs of ``evofql train``, PPO's among them: :mod:`evofql.analysis.learners_table`), is
exported the same way, run by run (:func:`~evofql.experiments.learner_runs.export_learner_runs`).
"""

from __future__ import annotations

from pathlib import Path


def register(subparsers) -> None:
    parser = subparsers.add_parser("export", help="copy an experiment's compact results "
                                                  "into results/NAME")
    parser.add_argument("dir", type=Path,
                        help="the --out of 'evofql reproduce' or 'ablate', or a directory of "
                             "runs attempts-<B>/<learner>/<scenario>/seed-<NN>")
    parser.add_argument("target", type=Path, help="the exported copy, e.g. results/tables")
    parser.add_argument("--starts", type=int, nargs="+", default=[], metavar="N",
                        help="keep each run's start records of these attempts (its tables "
                             "as they began: 'evofql benchmark RUN --at-attempts N ...' "
                             "judges them from the export)")
    parser.set_defaults(run=run)


def run(args) -> int:
    from evofql.experiments.export import PLAN_FILES, export_experiment
    from evofql.experiments.learner_runs import export_learner_runs

    if not any((args.dir / name).exists() for name in PLAN_FILES.values()):
        copied = export_learner_runs(args.dir, args.target, starts=args.starts)
        print(f"exported {copied} finished learner runs to {args.target}, "
              f"{_size(args.target) / 1024:.0f} KB")
        return 0
    counts = export_experiment(args.dir, args.target, starts=args.starts)
    print(f"exported {counts.copied} finished runs to {args.target}: it holds "
          f"{counts.finished} of {counts.planned} planned runs, "
          f"{_size(args.target) / 1024:.0f} KB")
    return 0


def _size(directory: Path) -> int:
    return sum(p.stat().st_size for p in directory.rglob("*") if p.is_file())

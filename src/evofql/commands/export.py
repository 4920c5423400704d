"""``evofql export DIR results/NAME``: a reproduction's or an ablation's results as data.

Copies the plan, a reproduction's copies of its scenario files (``scenarios/``) and, per
finished run, ``config.json``, ``attempts.csv``, ``summary.json``, ``evolution.csv``,
``qtable.json`` and ``finished.json`` (no trajectories, attempt starts or checkpoints: a
few kilobytes a run) from the ``--out`` directory of ``evofql reproduce`` or ``evofql
ablate`` into ``results/NAME`` (:mod:`evofql.experiments.export`); rerun it as
runs finish, the runs already exported are kept. ``evofql results`` then generates
``docs/results.md`` from ``results/``, and ``evofql reproduce --from-results results/NAME``
resumes the experiment from the exported runs.
"""

from __future__ import annotations

from pathlib import Path


def register(subparsers) -> None:
    parser = subparsers.add_parser("export", help="copy an experiment's compact results "
                                                  "into results/NAME")
    parser.add_argument("dir", type=Path, help="the --out of 'evofql reproduce' or 'ablate'")
    parser.add_argument("target", type=Path, help="the exported copy, e.g. results/tables")
    parser.set_defaults(run=run)


def run(args) -> int:
    from evofql.experiments.export import export_experiment

    counts = export_experiment(args.dir, args.target)
    size = sum(p.stat().st_size for p in args.target.rglob("*") if p.is_file())
    print(f"exported {counts.copied} finished runs to {args.target}: it holds "
          f"{counts.finished} of {counts.planned} planned runs, {size / 1024:.0f} KB")
    return 0

"""``evofql ablate``: the ablation that chooses the ``evofql`` preset's ingredients.

Example::

    evofql ablate --out results/ablation                    # 5 seeds x 50 attempts
    evofql ablate --out results/ablation --table-only       # the table of what has finished
    evofql ablate --out /tmp/smoke --seeds 1 --budget 3     # a smoke test, a few minutes

Runs (:mod:`evofql.experiments.ablation`): on ``curve`` and ``s-curve``, the ``paper``
preset (``base``), each ingredient added to it, all of them (``full``), and each dropped
from all of them, one run per seed. They run as the jobs of ``evofql reproduce`` do, one
single-threaded job per worker (or on a Dask cluster with ``--scheduler``); rerunning the
same command skips the finished runs and resumes interrupted ones. The table, also written
to ``DIR/ablation.md``, is built from the runs finished so far and says how many that is.
"""

from __future__ import annotations

import os
from pathlib import Path

from evofql.commands.reproduce import add_from_results_argument, seed_from_args
from evofql.experiments.ablation import ABLATION_SCENARIOS, AblationSettings


def register(subparsers) -> None:
    defaults = AblationSettings()
    parser = subparsers.add_parser("ablate",
                                   help="ablate the evofql preset's ingredients over seeds")
    parser.add_argument("--out", type=Path, required=True, help="output directory")
    parser.add_argument("--seeds", type=int, default=defaults.num_seeds,
                        help=f"seeds per variant (default: {defaults.num_seeds})")
    parser.add_argument("--budget", type=int, default=defaults.num_attempts,
                        help=f"attempts per run (default: {defaults.num_attempts})")
    parser.add_argument("--time-limit", type=float, default=None, metavar="SECONDS",
                        help="simulated seconds per attempt (default: the scenario's)")
    parser.add_argument("--scenarios", nargs="+", choices=ABLATION_SCENARIOS,
                        default=list(ABLATION_SCENARIOS),
                        help="scenarios (default: curve and s-curve; the maze is kept for "
                             "judging the preset)")
    parser.add_argument("--ingredients", nargs="+", default=None, metavar="NAME",
                        help="ingredients to ablate (default: every one)")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                        help="local worker processes (default: one per core)")
    parser.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                        help="run on this Dask scheduler instead of a local pool")
    parser.add_argument("--table-only", action="store_true",
                        help="run nothing: write and print the table of the finished runs "
                             "(the settings are read from DIR/ablation.json)")
    add_from_results_argument(parser, "ablation", "results/ablation")
    parser.add_argument("--quiet", action="store_true", help="no progress display")
    parser.set_defaults(run=run)


def run(args) -> int:
    from rich.console import Console

    from evofql.analysis.ablation_table import ablation_markdown, ablation_results
    from evofql.experiments.ablation import (
        load_ablation_plan,
        plan_ablation,
        save_ablation_plan,
    )
    console = Console()
    if not args.table_only:
        seed_from_args(args, console)
    if args.table_only:
        settings = load_ablation_plan(args.out)
    else:
        settings = AblationSettings(
            scenarios=tuple(args.scenarios), num_seeds=args.seeds, num_attempts=args.budget,
            time_limit_s=args.time_limit,
            ingredients=tuple(args.ingredients) if args.ingredients else None)
        save_ablation_plan(settings, args.out)
    jobs = plan_ablation(settings, args.out)
    failed = []
    if not args.table_only:
        from evofql.experiments.batch_progress import job_progress
        from evofql.experiments.executor import make_executor, run_jobs
        with job_progress(console, disable=args.quiet) as on_change, \
                make_executor(args.workers, args.scheduler) as (executor, slots):
            results = run_jobs(jobs, executor, slots, on_change=on_change)
        failed = [r for r in results if r.status == "failed"]
        failure_file = args.out / "failures.txt"
        if failed:
            failure_file.write_text("".join(f"{r.job.key}: {r.error}\n" for r in failed))
        else:
            failure_file.unlink(missing_ok=True)
    document = ablation_markdown(settings, ablation_results(settings, jobs))
    (args.out / "ablation.md").write_text(document)
    print(document)
    console.print(f"table in {args.out / 'ablation.md'}; {len(failed)} runs failed"
                  + (f" (see {args.out / 'failures.txt'})" if failed else ""), markup=False)
    return 1 if failed else 0

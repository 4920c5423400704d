"""``evofql ablate``: the ablations that choose our navigators' ingredients.

Example::

    evofql ablate --out results/ablation                    # 5 seeds x 50 attempts
    evofql ablate --out results/ablation --table-only       # the table of what has finished
    evofql ablate --out /tmp/smoke --seeds 1 --budget 3     # a smoke test, a few minutes
    evofql ablate --study navigator --out runs/navigator-ablation   # across layouts

``--study preset`` (the default; :mod:`evofql.experiments.ablation`): on ``curve`` and
``s-curve``, the ``paper`` preset (``base``), each ingredient added to it, all of them
(``full``), and each dropped from all of them, one run per seed. ``--study navigator``
(:mod:`evofql.experiments.navigator_ablation`): the ``evofql`` preset learning across the
generated layouts (``base``), with every ingredient of the navigator (``full``) and each
dropped from it, one run per seed; then every finished run judged frozen on the validation
suite, and the decision rule applied. The runs go as the jobs of ``evofql reproduce`` do, one
single-threaded job per worker (or on a Dask cluster with ``--scheduler``); rerunning the
same command skips the finished runs and cells and resumes interrupted ones. The table, also
written to ``DIR/ablation.md``, is built from the runs finished so far and says how many
that is.
"""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path

from evofql.commands.reproduce import (
    add_from_results_argument,
    seed_from_args,
    warn_other_versions,
)
from evofql.commands.settings_flags import add_plan_config_arguments, settings_given
from evofql.experiments.ablation import ABLATION_SCENARIOS, AblationSettings
from evofql.experiments.ablation import PLAN_FILE as ABLATION_PLAN
from evofql.experiments.navigator_ablation import PLAN_FILE as NAVIGATOR_PLAN
from evofql.experiments.navigator_ablation import NavigatorAblationSettings

STUDIES = ("preset", "navigator")


def register(subparsers) -> None:
    preset, navigator = AblationSettings(), NavigatorAblationSettings()
    parser = subparsers.add_parser("ablate",
                                   help="ablate a navigator's ingredients over seeds")
    parser.add_argument("--out", type=Path, required=True, help="output directory")
    parser.add_argument("--study", choices=STUDIES, default="preset",
                        help="preset: the evofql preset's ingredients on curve and s-curve; "
                             "navigator: the navigator's across the generated layouts, "
                             "judged on the validation split (default: preset)")
    parser.add_argument("--seeds", type=int, default=None,
                        help=f"seeds per variant (default: {preset.num_seeds})")
    parser.add_argument("--first-seed", type=int, default=None,
                        help="navigator: the first seed (default: "
                             f"{navigator.first_seed})")
    parser.add_argument("--budget", type=int, default=None,
                        help=f"attempts per run (default: preset {preset.num_attempts}, "
                             f"navigator {navigator.num_attempts})")
    parser.add_argument("--time-limit", type=float, default=None, metavar="SECONDS",
                        help="simulated seconds per attempt (and navigator: per validation "
                             "episode; default: the scenario's or each layout's own)")
    parser.add_argument("--scenarios", nargs="+", choices=ABLATION_SCENARIOS, default=None,
                        help="preset: scenarios (default: curve and s-curve; the maze is "
                             "kept for judging the preset)")
    parser.add_argument("--ingredients", nargs="+", default=None, metavar="NAME",
                        help="ingredients to ablate (default: preset every one; navigator "
                             f"{' '.join(navigator.ingredients or ('every one',))})")
    parser.add_argument("--base-ingredients", nargs="*", default=None, metavar="NAME",
                        help="navigator: ingredients every variant has, not ablated "
                             f"(default: {' '.join(navigator.base_ingredients)})")
    parser.add_argument("--variants", nargs="+", default=None, metavar="NAME",
                        help="navigator: run these variants only (base and full among them), "
                             "e.g. a confirmation's base full on fresh seeds: compared, not "
                             "chosen between (default: every one)")
    parser.add_argument("--validation-per-family", type=int, default=None, metavar="N",
                        help="navigator: validation layouts of each family (default: "
                             f"{navigator.validation_per_family})")
    parser.add_argument("--validation-episodes", type=int, default=None, metavar="N",
                        help="navigator: episodes per validation layout (default: "
                             f"{navigator.validation_episodes})")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                        help="local worker processes (default: one per core)")
    parser.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                        help="run on this Dask scheduler instead of a local pool")
    parser.add_argument("--table-only", action="store_true",
                        help="run nothing: write and print the table of the finished runs "
                             "(the settings are read from DIR's plan)")
    add_from_results_argument(parser, "ablation", "results/ablation")
    parser.add_argument("--quiet", action="store_true", help="no progress display")
    add_plan_config_arguments(parser, "ablation's settings",
                              "AblationSettings (navigator: NavigatorAblationSettings)",
                              "num_seeds=5")
    parser.set_defaults(run=run)


def _given(args, **names) -> dict:
    """The flags among ``names`` (flag attribute → setting) that were given."""
    return {setting: getattr(args, flag) for flag, setting in names.items()
            if getattr(args, flag) is not None}


def _preset_settings(args) -> AblationSettings:
    if args.first_seed is not None or args.validation_per_family is not None \
            or args.validation_episodes is not None or args.base_ingredients is not None \
            or args.variants is not None:
        raise ValueError("--first-seed, --base-ingredients, --variants and --validation-* go "
                         "with --study navigator")
    values = _given(args, seeds="num_seeds", budget="num_attempts", time_limit="time_limit_s")
    if args.scenarios:
        values["scenarios"] = tuple(args.scenarios)
    if args.ingredients:
        values["ingredients"] = tuple(args.ingredients)
    base, _ = settings_given(AblationSettings, AblationSettings(), args, "ablation settings")
    return dataclasses.replace(base, **values)


def _navigator_settings(args) -> NavigatorAblationSettings:
    """The settings the flags give; with none given, those of the plan in ``--out`` if it
    holds one (resuming an ablation started with other defaults: an earlier round's)."""
    from evofql.experiments.navigator_ablation import load_navigator_plan
    if args.scenarios:
        raise ValueError("--scenarios goes with --study preset: the navigator learns across "
                         "the generated layouts")
    values = _given(args, seeds="num_seeds", first_seed="first_seed", budget="num_attempts",
                    time_limit="time_limit_s",
                    validation_per_family="validation_per_family",
                    validation_episodes="validation_episodes")
    if args.ingredients:
        values["ingredients"] = tuple(args.ingredients)
    if args.base_ingredients is not None:
        values["base_ingredients"] = tuple(args.base_ingredients)
    if args.variants:
        values["only_variants"] = tuple(args.variants)
    base, given = settings_given(NavigatorAblationSettings, NavigatorAblationSettings(), args,
                                 "navigator ablation settings")
    if not values and not given and (args.out / NAVIGATOR_PLAN).exists():
        return load_navigator_plan(args.out)
    return dataclasses.replace(base, **values)


def _train(jobs, args, console) -> list:
    """Run the unfinished ``jobs``; the failed ones' results."""
    from evofql.experiments.batch_progress import job_progress
    from evofql.experiments.executor import make_executor, run_jobs
    with job_progress(console, disable=args.quiet) as on_change, \
            make_executor(args.workers, args.scheduler) as (executor, slots):
        results = run_jobs(jobs, executor, slots, on_change=on_change)
    return [f"{r.job.key}: {r.error}" for r in results if r.status == "failed"]


def _write_failures(out: Path, failed: list[str]) -> None:
    failure_file = out / "failures.txt"
    if failed:
        failure_file.write_text("".join(f"{line}\n" for line in failed))
    else:
        failure_file.unlink(missing_ok=True)


def _run_preset(args, console) -> tuple[str, list[str]]:
    from evofql.analysis.ablation_table import ablation_markdown, ablation_results
    from evofql.experiments.ablation import (
        load_ablation_plan,
        plan_ablation,
        save_ablation_plan,
    )
    if args.table_only:
        settings = load_ablation_plan(args.out)
    else:
        settings = _preset_settings(args)
        save_ablation_plan(settings, args.out)
    jobs = plan_ablation(settings, args.out)
    failed = [] if args.table_only else _train(jobs, args, console)
    return ablation_markdown(settings, ablation_results(settings, jobs)), failed


def _validate(settings, runs, args, console) -> list[str]:
    """Drive the validation cells of every finished run of ``runs``; the failed cells."""
    from evofql.experiments.batch_progress import job_progress
    from evofql.experiments.benchmark_run import FAILED, run_cells
    from evofql.experiments.jobs import is_finished
    from evofql.experiments.navigator_ablation import validation_cells, validation_plan
    finished = [run for run in runs if is_finished(run.job)]
    if not finished:
        return []
    cells = [cell for run in finished for cell in validation_cells(settings, run, args.out)]
    plan = validation_plan(settings, tuple(dict.fromkeys(cell.subject for cell in cells)))
    with job_progress(console, disable=args.quiet, what="validation cells",
                      key=lambda result: result.cell.key) as on_change:
        ended = run_cells(plan, cells, workers=args.workers, scheduler=args.scheduler,
                          on_change=on_change)
    return [f"{r.cell.out}: {r.error}" for r in ended if r.status == FAILED]


def _run_navigator(args, console) -> tuple[str, list[str]]:
    from evofql.analysis.navigator_ablation import ablation_validation
    from evofql.experiments.navigator_ablation import (
        load_navigator_plan,
        plan_runs,
        save_navigator_plan,
    )
    from evofql.report.navigator_ablation_markdown import navigator_ablation_markdown
    if args.table_only:
        settings = load_navigator_plan(args.out)
    else:
        settings = _navigator_settings(args)
        save_navigator_plan(settings, args.out)
    runs = plan_runs(settings, args.out)
    failed = []
    if not args.table_only:
        failed = _train([run.job for run in runs], args, console)
        failed += _validate(settings, runs, args, console)
    return navigator_ablation_markdown(ablation_validation(settings, args.out)), failed


def run(args) -> int:
    from rich.console import Console

    console = Console()
    if not args.table_only:
        seed_from_args(args, console)
        warn_other_versions(args.out / (NAVIGATOR_PLAN if args.study == "navigator"
                                        else ABLATION_PLAN))
    study = _run_navigator if args.study == "navigator" else _run_preset
    document, failed = study(args, console)
    if not args.table_only:
        _write_failures(args.out, failed)
    (args.out / "ablation.md").write_text(document)
    print(document)
    console.print(f"table in {args.out / 'ablation.md'}; {len(failed)} failed"
                  + (f" (see {args.out / 'failures.txt'})" if failed else ""), markup=False)
    return 1 if failed else 0

"""``evofql reproduce``: the paper's experiments (Section IV, Tables III–V) over seeds.

Example::

    evofql reproduce --table all --out runs/tables   # the full default, ~9 h on 2 cores
    evofql reproduce --quick --out runs/quick                   # every cell, minutes
    evofql export runs/tables results/tables                    # its results, as data
    evofql reproduce --table 3 --presets paper evofql --seeds 10 \
        --scenarios heldout/zigzag.yaml heldout/pillars.yaml --out runs/heldout  # held out

Every table is produced for each preset (``paper`` and ``tuned``, docs/design.md, and our
navigator ``evofql``, docs/navigator.md; ``--presets`` picks) and printed beside the paper's
values; ``DIR/tables/tables.csv`` and ``tables.md`` hold them, and
``evofql report DIR`` makes the HTML page. Tables III and IV share their runs (attempts to
the first success and solutions within the budget come from the same attempts); Table V's
runs start from the final Q-table of the R1 run, same preset, seed and evolution variant, on
the previous scenario, and are scheduled once that run has finished.

Preset ``paper`` runs the ego-motion-compensated HS pyramid where the paper ran classic
single-scale Horn–Schunck on the full 256² frame (Section III-A). So that a reader sees
what the paper's own perception gives, its Tables III and IV get two fidelity rows, R1 with
and without evolution with ``flow_method="classic"`` and every other setting the preset's,
beside the paper's values of the same models (``--fidelity``, the default where ``paper``
is among the presets; ``--no-fidelity`` leaves them out; a resumed reproduction keeps its
plan's choice). The claims are tested on the main rows only. Runs go in three groups, each
seed-major (every cell's seed 0 first, then seed 1…): R1 evo from scratch of every preset,
then the other runs, the fidelity runs last (:mod:`~evofql.experiments.executor`), so that
a reproduction stopped early has the same seeds in every cell of a group.

``--scenarios`` takes scenario files beside the paper's names, for Tables III and IV
(:mod:`~evofql.experiments.scenario_files`): a navigator judged on layouts it was not
chosen on (``heldout/``). Each file is loaded when the plan is made (a one-line error naming
it otherwise), recorded in ``plan.json`` as given and copied into ``DIR/scenarios/<stem>.yaml``;
its runs go in ``runs/<preset>/<stem>/…`` and are made on that copy, so a reproduction
resumes with the same command from any directory (the file is read only for a new plan; one
edited since is refused), and Dask workers need only see DIR. Its columns, ``zigzag
(heldout/zigzag.yaml)``, stand beside "not in the paper"; Table V's transfers stay between
the paper's scenarios, and the claims are tested on those only.

``--navigator RUN`` adds, beside the presets learning from scratch, a trained navigator in
the paper's own setting (:mod:`~evofql.experiments.trained_navigator`): one run per scenario
of Tables III and IV and seed, from the final Q-table of the finished training run ``RUN``
(e.g. a navigator trained across layouts) and with that run's settings, learning on, in
``runs/navigator/…``; ``RUN`` is copied into ``DIR/navigator/`` when the plan is made. A
reproduction without one may be given one later (``--from-results results/layout-learning
--navigator RUN``: the presets' runs are copied, and only the navigator's are made).

``evofql export DIR results/NAME`` copies the finished runs' compact files into the
repository (:mod:`evofql.experiments.export`); ``--from-results results/NAME`` copies them
back into a fresh ``--out`` so that a reproduction resumes from the committed data; given
another plan (other presets, say), it copies the export's runs that this plan has too, the
same directory and settings: ``--presets paper-classic --from-results results/tables``
takes the fidelity rows of ``paper`` as the R1 runs of ``paper-classic``, which they are.

Runs are independent jobs, one single-threaded job per core on a local process pool, or on
a Dask cluster with ``--scheduler tcp://HOST:PORT`` (the same code path; the workers must
see DIR at the same path). On Dask, start the workers the usual way, ``dask worker
tcp://HOST:PORT`` (one thread per core): each thread runs one job at a time, in a fresh
process of its own. A worker killed mid-run has its jobs rerun on another worker, resumed
from their checkpoints; if the scheduler goes away, the command stops with a one-line error,
and once a scheduler and workers are up again the same command goes on. Restarting the same
command skips the finished runs and resumes interrupted ones; a failed run is reported (its
traceback in ``error.txt`` of its directory) and the others go on. Dask sends pickled code and
data between client, scheduler and workers, unauthenticated unless TLS is configured: whoever
reaches the scheduler's port can run code on the workers and answer this command. Keep the
cluster on loopback (``dask scheduler --host 127.0.0.1``) or a private network.

Size of the default, the full experiment of ``results/tables``: 42 sets of runs
(3 presets × (3 scenarios × 2 R1 models + 2 transfers × 2 models), plus 3 scenarios × 2 R0
models for ``evofql`` and as many that ``paper`` and ``tuned`` share) × 10 seeds × 50
attempts = 420 runs, 21000 attempts, plus the fidelity rows: 6 sets (3 scenarios × 2 R1
models of ``paper``) × 10 seeds = 60 runs of classic HS on the full 256² frame. What they
took on the project's shared 2-core machine is the "Wall time" table of docs/results.md,
generated from the runs' file times (:mod:`~evofql.experiments.wall_time`); the classic flow
costs several times the default's a step (docs/speed.md), so the fidelity rows take a large
share of it. ``--seeds 5`` halves the rest, ``--budget 100`` about doubles it.
``--quick`` (2 seeds, 2 attempts of at most 10 s: 84 runs and 12 of the fidelity rows) checks
in minutes that every cell, table and the report are made; its cells are too short to reach
the target, so it is a test of the pipeline, not a result.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from evofql.commands.settings_flags import add_plan_config_arguments, settings_given
from evofql.experiments.jobs import (
    FIDELITY_PRESET,
    MODEL_NAMES,
    QUICK,
    SCENARIOS,
    PlanSettings,
    fidelity_by_default,
)
from evofql.learners.preset_names import PRESETS

DEFAULTS = PlanSettings()


def register(subparsers) -> None:
    parser = subparsers.add_parser("reproduce", help="run the paper's Tables III-V over seeds")
    parser.add_argument("--table", choices=("3", "4", "5", "all"), default=None,
                        help="which table (default: all; 3 and 4 share their runs)")
    parser.add_argument("--out", type=Path, required=True, help="output directory")
    parser.add_argument("--seeds", type=int, default=None,
                        help=f"seeds per cell (default: {DEFAULTS.num_seeds})")
    parser.add_argument("--first-seed", type=int, default=None,
                        help="the first seed of every cell (default: 0); e.g. 10 to confirm "
                             "on seeds 10-19 what seeds 0-9 chose")
    parser.add_argument("--budget", type=int, default=None,
                        help=f"attempts per run, Tables III-IV (default: {DEFAULTS.num_attempts})")
    parser.add_argument("--transfer-budget", type=int, default=None,
                        help="attempts per run, Table V "
                             f"(default: {DEFAULTS.num_transfer_attempts})")
    parser.add_argument("--time-limit", type=float, default=None, metavar="SECONDS",
                        help="simulated seconds per attempt (default: the scenario's, 120)")
    parser.add_argument("--presets", nargs="+", choices=PRESETS, default=None,
                        help="presets (default: paper, tuned and evofql)")
    parser.add_argument("--scenarios", nargs="+", default=None, metavar="SCENARIO",
                        help=f"scenarios: the paper's ({', '.join(SCENARIOS)}; default: all "
                             "three) and scenario files (YAML, Tables III-IV only; loaded "
                             "and copied into OUT/scenarios/ when the plan is made, so a "
                             "resumed reproduction reads the copy from any directory; the "
                             "file's stem names its runs' directory)")
    parser.add_argument("--models", nargs="+", choices=MODEL_NAMES, default=None,
                        help="the models of Tables III-IV to run (default: all four; e.g. "
                             "r1-evo alone, the paper's proposed model)")
    parser.add_argument("--fidelity", action=argparse.BooleanOptionalAction, default=None,
                        help="add the fidelity rows to Tables III-IV of preset paper: its R1 "
                             "runs with the paper's own flow, classic single-scale HS "
                             "(default: the resumed plan's; a new one: on when paper is "
                             "among the presets and runs another flow)")
    parser.add_argument("--quick", action="store_true",
                        help=f"{QUICK.num_seeds} seeds, {QUICK.num_attempts} attempts of at "
                             f"most {QUICK.time_limit_s:g} s: every cell in minutes "
                             "(other flags override)")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                        help="local worker processes (default: one per core)")
    parser.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                        help="run on this Dask scheduler instead of a local pool")
    parser.add_argument("--navigator", default=None, metavar="RUN",
                        help="also run a trained navigator in Tables III-IV's scenarios: "
                             "one run per scenario and seed from the final Q-table of this "
                             "finished training run, with its settings, learning on "
                             "(copied into OUT/navigator/; default: the resumed plan's, "
                             "else none)")
    add_from_results_argument(parser, "reproduction", "results/tables")
    parser.add_argument("--quiet", action="store_true", help="no progress display")
    add_plan_config_arguments(parser, "plan's settings", "PlanSettings", "num_seeds=5")
    parser.set_defaults(run=run)


def add_from_results_argument(parser, what: str, example: str) -> None:
    """``--from-results``, shared by ``reproduce`` and ``ablate``."""
    parser.add_argument("--from-results", type=Path, default=None, metavar="RESULTS",
                        help=f"first copy the finished runs of an exported {what} "
                             f"(evofql export; e.g. {example}) into --out, so that only "
                             "the others run; export --out there again afterwards")


def warn_other_versions(plan: Path) -> None:
    """Say on stderr when the experiment whose plan file is ``plan`` was started under other
    versions of Python or of the libraries that compute its numbers
    (:func:`~evofql.training.provenance.other_versions`): its new runs will not be, bit for
    bit, those the versions it started with would make."""
    import json

    from evofql.training.provenance import other_versions

    if not plan.is_file():
        return
    differing = other_versions(json.loads(plan.read_text(encoding="utf-8")).get("provenance"))
    if differing:
        print(f"note: {plan.parent} was started with {', '.join(differing)}; its new runs "
              "will not be, bit for bit, those its first versions would make "
              "(constraints.txt; docs/design.md, \"Reproducing a result bit for bit\")",
              file=sys.stderr)


def seed_from_args(args, console, settings: PlanSettings | None = None) -> None:
    """With ``--from-results``, copy its finished runs into ``--out`` and say how many (with
    ``settings``, a reproduction's plan: only those it has, where it is not the export's,
    :func:`~evofql.experiments.export.seed_from_results`)."""
    if args.from_results is None:
        return
    from evofql.experiments.export import seed_from_results

    seeded = seed_from_results(args.from_results, args.out, settings)
    console.print(f"copied {seeded.copied} finished runs from {args.from_results}; "
                  f"{seeded.finished} of {seeded.planned} planned runs finished in "
                  f"{args.out}", markup=False)


def settings_from_args(args) -> PlanSettings:
    """The plan's settings: ``--quick``'s or the defaults, then ``--config``'s file, then
    ``--set``'s, then the flags, each over the one before."""
    base, given = plan_settings_given(QUICK if args.quick else DEFAULTS, args)
    tables = (base.tables if args.table is None else
              (3, 4, 5) if args.table == "all" else (int(args.table),))
    pick = {"num_seeds": args.seeds, "first_seed": args.first_seed,
            "num_attempts": args.budget,
            "num_transfer_attempts": args.transfer_budget,
            "time_limit_s": args.time_limit,
            "presets": tuple(args.presets) if args.presets else None,
            "scenarios": tuple(args.scenarios) if args.scenarios else None,
            "models": tuple(args.models) if args.models else None,
            "navigator": args.navigator}
    values = {k: v if v is not None else getattr(base, k) for k, v in pick.items()}
    fidelity = (base.fidelity if args.fidelity is None and "fidelity" in given
                else fidelity_from_args(args, values["presets"]))
    return PlanSettings(tables=tables, fidelity=fidelity, **values)


def plan_settings_given(base: PlanSettings, args) -> tuple[PlanSettings, set[str]]:
    """``base`` with what ``--config`` and ``--set`` give, and the keys they give
    (:func:`~evofql.commands.settings_flags.settings_given`)."""
    return settings_given(PlanSettings, base, args, "plan settings")


def fidelity_from_args(args, presets) -> bool:
    """``--fidelity`` or ``--no-fidelity``; neither: the plan's of the reproduction resumed
    (``--out``'s, else that of ``--from-results``; none where ``presets`` lack the fidelity
    rows' preset), or for a new one :func:`~evofql.experiments.jobs.fidelity_by_default`."""
    from evofql.experiments.reproduction import PLAN_FILE, read_plan

    if args.fidelity is not None:
        return args.fidelity
    for root in (args.out, args.from_results):
        if root is not None and (root / PLAN_FILE).is_file():
            return read_plan(root / PLAN_FILE).fidelity and FIDELITY_PRESET in presets
    return fidelity_by_default(presets)


def run(args) -> int:
    from rich.console import Console

    from evofql.analysis.claims import NO_CLAIMS
    from evofql.analysis.tables import CELL_LEGEND
    from evofql.experiments.batch_progress import job_progress
    from evofql.experiments.reproduction import PLAN_FILE
    from evofql.report.reproduction import reproduce
    settings = settings_from_args(args)
    console = Console()
    seed_from_args(args, console, settings)
    resumed = args.out / PLAN_FILE  # else the runs taken from --from-results, if any
    warn_other_versions(resumed if resumed.is_file() or args.from_results is None
                        else args.from_results / PLAN_FILE)
    try:
        with job_progress(console, disable=args.quiet) as on_change:
            outcome = reproduce(settings, args.out, workers=args.workers,
                                scheduler=args.scheduler, on_change=on_change)
    except KeyboardInterrupt:
        print(f"\nstopped; the finished runs in {args.out} are kept and the others continue "
              "from their last checkpoint: resume with the same command", file=sys.stderr)
        return 130
    for table in outcome.tables:
        console.print(rich_table(table))
    console.print(CELL_LEGEND, markup=False)
    if outcome.tables and not outcome.claims:
        console.print(NO_CLAIMS, markup=False)
    for claim in outcome.claims:
        console.print(f"{claim.preset}: {claim.claim}: {claim.verdict} ({claim.detail})"
                      + (f"; power: {claim.power_note}" if claim.power_note else ""),
                      markup=False)
    failed = [r for r in outcome.results if r.status == "failed"]
    counts = {s: sum(r.status == s for r in outcome.results) for s in ("done", "skipped")}
    console.print(f"{counts['done']} runs done, {counts['skipped']} skipped (finished before), "
                  f"{len(failed)} failed; tables in {args.out / 'tables'}; "
                  f"report: evofql report {args.out}")
    return 1 if failed else 0


def rich_table(table):
    """``table`` as a :class:`rich.table.Table`, our cells beside the paper's."""
    from rich.table import Table as RichTable
    from rich.text import Text

    shown = RichTable(title=table.title, show_lines=True)
    shown.add_column("Model")
    for column in table.columns:
        shown.add_column(f"{column.label}\nours")
        shown.add_column("paper", style="dim")
    for row in table.rows:
        cells = []
        for column in table.columns:
            cells += [Text(table.ours(row, column)), Text(table.paper(row, column))]
        shown.add_row(row.label, *cells)
    return shown

"""``evofql benchmark``: trained runs and baselines driven on a fixed suite of generated
layouts, with the navigation metrics and their intervals, and the page that shows them.

Two forms::

    evofql benchmark RUN_DIR ... --policy NAME ... --suite test --out DIR
    evofql benchmark --report DIR --markdown docs/benchmark.md [--check]

The first drives every subject (a finished training run's final Q-table, greedy and frozen,
or a PPO run's saved model, each in its own perception, drive, camera and safety routine;
``--policy NAME``, repeatable, a baseline of :data:`evofql.baselines.registry.BASELINES` with
the defaults; ``--guarded-policy NAME`` one behind the navigator's sonar safety routine,
:mod:`evofql.evaluation.guarded`) for ``--episodes`` episodes (default 2) on every layout of
the suite (``--per-family`` of each family, default 25: 100 layouts) and on each ``--scenario`` (a
shipped name or a file, repeatable: its own group in the tables, ``scenario <name>``, outside
the overall figures), from the same seeded jittered starts for every subject (``--seed``). It
writes into DIR, per subject and layout, ``cells/<subject>/<layout>/`` with ``episodes.csv``,
``paths.csv`` (the position every second) and ``cell.json``, and once every cell is done
``benchmark.csv`` and ``benchmark.json`` (per subject, family and overall: the success,
collision and timeout rates with Wilson 95 % intervals, SPL with a cluster-bootstrap 95 %
interval, the layouts resampled, and the median time to target) and a ``README.md`` of the
directory (the layout of DIR:
:mod:`evofql.experiments.benchmark_run`; the method: :mod:`evofql.analysis.benchmark`).
``--time-limit`` replaces every layout's time limit (default: each layout's own, 120 s).

A subject's label comes from its ``config.json`` (learner, preset, reward and evolution, what
it trained in, seed) or its baseline's name, and names its row and directory; two subjects
with one label are refused in one line. ``--ablation DIR`` (repeatable) adds every finished
run of the navigator ablation in DIR, labelled by its variant and seed instead (``full, seed
100``: the variants of a seed share a config's label). ``DIR/benchmark-plan.json`` records
the plan: the same command resumes a stopped benchmark (the done cells are skipped, and it
ends with the same files as one never stopped); the same command with other subjects adds
them (its plan then holds the first subjects and the new ones, their cells on the same
starts, and the figures are written anew); another plan in the same DIR is refused in one
line.
``--workers N`` drives N cells at a time in a pool of processes (default: one per core; 1:
in this process), ``--scheduler tcp://HOST:PORT`` on a Dask cluster, as ``evofql reproduce``
runs its jobs (the workers must see DIR and the runs at the same paths); the files are the
same whichever. A cell that fails is reported and the others go on; the exit status is then
1 and ``benchmark.csv`` waits for a rerun.

An episode costs about its control steps (1200 at most, at a generated layout's 120 s) times
what ``evofql bench step`` measures a step (docs/speed.md), plus building its scene and
shortest paths; the default benchmark drives 100 layouts × 2 episodes a subject.

The second form writes the page of a finished benchmark (the method, the subjects, the table
by family, the overall figures) to ``--markdown`` and the figure of every subject's paths on
16 layouts of the suite to ``figures/benchmark-paths.png`` beside it
(:mod:`evofql.report.benchmark_markdown`); with ``--check`` it writes nothing and exits 1
when the page differs from what DIR generates.
"""

from __future__ import annotations

import collections
import dataclasses
import os
import sys
from pathlib import Path

from evofql.commands.evaluate import BASELINE_NAMES
from evofql.commands.settings_flags import add_plan_config_arguments, settings_given
from evofql.learners.fql.ingredients import SAFETY_DISTANCE_M, SAFETY_RING_M

SUITES = ("train", "validation", "test")
"""The splits of :data:`evofql.world.layouts.SPLITS`, kept here so that the parser does not
import the layouts."""


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "benchmark", help="drive trained runs and baselines on a fixed suite of generated "
                          "layouts; or write the page of a benchmark (--report)")
    parser.add_argument("run_dirs", type=Path, nargs="*", metavar="RUN_DIR",
                        help="finished training runs (FQL or PPO) to benchmark")
    parser.add_argument("--ablation", action="append", type=Path, default=[], metavar="DIR",
                        help="every finished run of the navigator ablation in DIR (evofql "
                             "ablate --study navigator), labelled by variant and seed, e.g. "
                             "'full, seed 100' (repeatable)")
    parser.add_argument("--policy", action="append", choices=BASELINE_NAMES, default=[],
                        help="a baseline to benchmark (repeatable)")
    parser.add_argument("--guarded-policy", action="append", choices=BASELINE_NAMES,
                        default=[], metavar="NAME",
                        help="a baseline to benchmark behind the navigator's sonar safety "
                             "routine, as a subject of its own (repeatable)")
    parser.add_argument("--guard-distance-m", type=float, default=SAFETY_DISTANCE_M,
                        metavar="METRES",
                        help="the routine's distance for --guarded-policy (default: the "
                             f"navigator's, {SAFETY_DISTANCE_M:g})")
    parser.add_argument("--guard-ring-m", type=_metres_or_none, default=SAFETY_RING_M,
                        metavar="METRES|none",
                        help="the routine's ring for --guarded-policy (default: the "
                             f"navigator's, {SAFETY_RING_M:g}; none: the central routine "
                             "alone)")
    parser.add_argument("--at-attempts", type=int, nargs="+", default=[], metavar="N",
                        help="drive each FQL run's tables as each attempt N began instead of "
                             "its final one (its starts/ records; the attempt after its last: "
                             "the final table; the run need not be finished): its learning "
                             "curve, and the training cost to a success rate")
    parser.add_argument("--suite", choices=SUITES, default=None,
                        help="the split whose fixed suite of layouts is driven (default: test)")
    parser.add_argument("--per-family", type=int, default=None, metavar="N",
                        help="layouts of each family (default: 25; 0: the --scenario only)")
    parser.add_argument("--episodes", type=int, default=None,
                        help="episodes per subject and layout (default: 2)")
    parser.add_argument("--scenario", action="extend", nargs="+", default=[],
                        metavar="SCENARIO",
                        help="shipped scenarios or scenario files to drive in as well, each "
                             "its own group (copied into DIR/scenarios/)")
    parser.add_argument("--time-limit", type=float, default=None, metavar="SECONDS",
                        help="simulated seconds per episode on every layout (default: each "
                             "layout's own)")
    parser.add_argument("--seed", type=int, default=None,
                        help="seed of every layout's starts and the policies' draws "
                             "(default: 0)")
    parser.add_argument("--out", type=Path, default=None, metavar="DIR",
                        help="the benchmark's directory (a rerun resumes it)")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                        help="cells driven at once (default: one per core; 1: in this process)")
    parser.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                        help="drive the cells on this Dask scheduler instead of a local pool")
    parser.add_argument("--quiet", action="store_true", help="no progress display")
    parser.add_argument("--report", type=Path, default=None, metavar="DIR",
                        help="write the page of the finished benchmark in DIR instead "
                             "(with --markdown)")
    parser.add_argument("--learning", type=Path, default=None, metavar="RESULTS",
                        help="with --report: also tabulate this exported reproduction on "
                             "generated layouts (learning in the layout itself, e.g. "
                             "results/layout-learning)")
    parser.add_argument("--navigator", action="append", default=[], metavar="PATTERN",
                        help="with --report: judge the navigator's targets on the subjects "
                             "whose directory names (DIR/cells/NAME) match PATTERN (fnmatch; "
                             "repeat to add)")
    parser.add_argument("--markdown", type=Path, default=None, metavar="FILE",
                        help="the page to write with --report (docs/benchmark.md); its figure "
                             "goes into figures/ beside it")
    parser.add_argument("--check", action="store_true",
                        help="with --report: write nothing; exit 1 if FILE differs from what "
                             "DIR generates")
    add_plan_config_arguments(parser, "benchmark's settings", "BenchmarkPlan",
                              "per_family=10")
    parser.set_defaults(run=run)


def _metres_or_none(text: str) -> float | None:
    return None if text.lower() == "none" else float(text)


def _plan(args):
    """The plan that the subjects given, then ``--config``, ``--set`` and the flags ask for,
    each over the one before (a one-line error for a subject that is none)."""
    from evofql.experiments.benchmark_plan import BenchmarkPlan, baseline_subject

    subjects = [subject for path in args.run_dirs for subject in _run_subjects(path, args)]
    subjects += [subject for path in args.ablation for subject in _ablation_subjects(path, args)]
    subjects += [baseline_subject(name) for name in args.policy]
    subjects += [baseline_subject(name, args.guard_distance_m, args.guard_ring_m)
                 for name in args.guarded_policy]
    plan, _ = settings_given(
        BenchmarkPlan, BenchmarkPlan(subjects=tuple(subjects)), args, "benchmark settings",
        fixed=("subjects",),
        build=lambda data: BenchmarkPlan(**{k: tuple(v) if isinstance(v, list) else v
                                            for k, v in data.items()}))
    flags = {"suite": args.suite, "per_family": args.per_family,
             "num_episodes": args.episodes, "seed": args.seed,
             "time_limit_s": args.time_limit,
             "scenarios": tuple(args.scenario) if args.scenario else None}
    return dataclasses.replace(plan, **{k: v for k, v in flags.items() if v is not None})


def _run_subjects(path, args) -> list:
    """The run in ``path``'s subjects: its final table or model, or with ``--at-attempts``
    its tables as each of those attempts began (the attempt after the last: the final)."""
    from evofql.experiments.benchmark_plan import run_subject

    if not args.at_attempts:
        return [run_subject(path)]
    return [run_subject(path, attempt) for attempt in args.at_attempts]


def _ablation_subjects(path, args) -> list:
    """The finished runs of the navigator ablation in ``path``, labelled by variant and
    seed, as ``--at-attempts`` asks (:func:`~.navigator_ablation.ablation_subjects`)."""
    from evofql.experiments.navigator_ablation import PLAN_FILE, ablation_subjects

    if not (path / PLAN_FILE).is_file():
        raise ValueError(f"--ablation {path}: no navigator ablation there (no {PLAN_FILE})")
    return ablation_subjects(path, tuple(args.at_attempts or ()))


def _overall_line(results, subject) -> str:
    from evofql.experiments.benchmark_plan import OVERALL

    group = OVERALL if OVERALL in results.groups else results.groups[0]
    cell = results.cell(subject, group)
    time = ("no success" if cell.median_time_s is None
            else f"median time to target {cell.median_time_s:.1f} s")
    return (f"{subject.label}: {group}, {cell.num_episodes} episodes: success "
            f"{cell.success.rate:.0%} [{cell.success.low:.0%}, {cell.success.high:.0%}], "
            f"collision {cell.collision.rate:.0%}, timeout {cell.timeout.rate:.0%}, SPL "
            f"{cell.spl:.2f} [{cell.spl_interval[0]:.2f}, {cell.spl_interval[1]:.2f}], {time}")


def _benchmark(args) -> int:
    from rich.console import Console

    from evofql.analysis.benchmark import read_benchmark
    from evofql.experiments.batch_progress import job_progress
    from evofql.experiments.benchmark_plan import save_plan
    from evofql.experiments.benchmark_run import FAILED, plan_cells, run_cells
    from evofql.report.benchmark_files import write_benchmark_files

    plan = save_plan(_plan(args), args.out)
    cells = plan_cells(plan, args.out)
    console = Console()
    try:
        with job_progress(console, disable=args.quiet, what="cells",
                          key=lambda result: result.cell.key) as on_change:
            ended = run_cells(plan, cells, workers=args.workers, scheduler=args.scheduler,
                              on_change=on_change)
    except KeyboardInterrupt:
        print(f"\nstopped; the cells done are kept in {args.out}: resume with the same "
              "command", file=sys.stderr)
        return 130
    counts = collections.Counter(result.status for result in ended)
    print(f"{len(cells)} cells ({len(plan.subjects)} subjects × {len(cells) // len(plan.subjects)}"
          f" layouts): {counts['done']} done, {counts['skipped']} done before, "
          f"{counts[FAILED]} failed")
    if counts[FAILED]:
        print(f"{counts[FAILED]} cells failed (their errors above): rerun the same command "
              "to retry them; benchmark.csv is written once every cell is done",
              file=sys.stderr)
        return 1
    results = read_benchmark(args.out)
    written = write_benchmark_files(args.out, results)
    for subject in plan.subjects:
        print(_overall_line(results, subject))
    print(f"wrote {', '.join(map(str, written))}; the page: evofql benchmark --report "
          f"{args.out} --markdown FILE")
    return 0


def _page_command(args) -> str:
    """The command that writes the page asked for, as given (``--check`` left out)."""
    import shlex

    words = ["evofql", "benchmark", "--report", str(args.report)]
    if args.learning is not None:
        words += ["--learning", str(args.learning)]
    for pattern in args.navigator:
        words += ["--navigator", pattern]
    return shlex.join([*words, "--markdown", str(args.markdown)])


def _report(args) -> int:
    from evofql.report.benchmark_markdown import benchmark_page, write_benchmark_page

    page = {"command": _page_command(args), "source": str(args.report)}
    if args.check:
        _, document = benchmark_page(args.report, args.learning, args.navigator, **page)
        current = args.markdown.read_text(encoding="utf-8") if args.markdown.exists() else None
        if current != document:
            print(f"{args.markdown} differs from what {args.report} generates: rerun evofql "
                  f"benchmark --report {args.report} --markdown {args.markdown}",
                  file=sys.stderr)
            return 1
        print(f"{args.markdown} is what {args.report} generates")
        return 0
    written = write_benchmark_page(args.report, args.markdown, args.learning,
                                   args.navigator, **page)
    print(f"wrote {', '.join(map(str, written))}")
    return 0


def run(args) -> int:
    if args.report is not None:
        if args.markdown is None:
            raise ValueError("--report DIR needs --markdown FILE, the page to write")
        if args.run_dirs or args.ablation or args.policy or args.at_attempts \
                or args.out is not None:
            raise ValueError("--report writes the page of a benchmark; it takes no subject "
                             "and no --out")
        return _report(args)
    if args.markdown is not None or args.check or args.navigator:
        raise ValueError("--markdown, --navigator and --check go with --report DIR")
    if args.out is None:
        raise ValueError("benchmark needs --out DIR, the benchmark's directory")
    return _benchmark(args)

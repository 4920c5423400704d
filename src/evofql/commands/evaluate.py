"""``evofql evaluate``: a frozen policy from jittered starts, with the navigation metrics.

Two forms:

- ``evofql evaluate RUN_DIR [RUN_DIR ...]``: each run's final Q-table (or a PPO run's saved
  model), greedy (no learning), in the run's scenario, drive and camera
  (:mod:`evofql.experiments.evaluations`); with ``--learning online``, a FQL table greedy but
  learning within each episode as in training, from the trained table at every start; with
  ``--scenario S``, in scenario S instead (a shipped name or a file), every other setting the
  run's own (perception, drive, camera, safety routine, time limit);
- ``evofql evaluate --policy NAME --scenario S``: a baseline that needs no learning
  (:data:`evofql.baselines.registry.BASELINES`: ``flow-balance``, ``braitenberg``, ``random``,
  ``forward``, ``bug2``, ``potential-field``) in scenario S (a shipped name or a file),
  with the default drive and camera.

Examples::

    evofql evaluate runs/demo/train --episodes 20
    evofql evaluate runs/tables/runs/*/*/r1-evo/seed-* --episodes 20 --workers 2
    evofql evaluate runs/demo/train --scenario heldout/zigzag.yaml --episodes 20
    evofql evaluate --policy flow-balance --scenario curve --episodes 20

Writes ``episodes.csv`` (one row per episode) and ``evaluation.json`` (success rate,
collision rate, SPL, time to target, and what was evaluated; see :mod:`evofql.evaluation.episodes`)
into ``--out``; by default ``RUN_DIR/evaluation`` (``evaluation-disc`` with ``--success
disc``, ``evaluation-online`` with ``--learning online``, ``evaluation-online-disc`` with
both; with ``--scenario S``, ``evaluation-<name of S>`` and the same suffixes, e.g.
``evaluation-zigzag-disc``: a scenario whose name would give one of the four folders above,
``disc``, ``online`` or ``online-disc``, needs ``--out``; each run its own; ``--out`` takes a
single RUN_DIR), or for a baseline ``evaluations/<policy>-<scenario name>`` under the
current directory. The ``evaluation.json`` of a run evaluated with ``--scenario`` names the
scenario as given (``scenario``) and the run's own (``trained_scenario``).

Runs are skipped, and said so, when they are not finished (no ``finished.json``: still
training, or stopped) or were evaluated before with the same settings (so
that a stopped command resumes; ``--force`` evaluates them again). ``--workers N`` evaluates
N runs at a time, each in a process of its own; the files are the same whatever N. With
several runs, a progress bar, then one line per run and the runs pooled: the mean and
median success rate over runs, and how many reach the target in at least 80 % of the
episodes. The exit status is 1 when a run failed (its error is printed; the others go on).
"""

from __future__ import annotations

import collections
import contextlib
import sys
from collections.abc import Callable, Iterator
from pathlib import Path

from evofql.commands.settings_flags import add_plan_config_arguments, settings_given
from evofql.sim.factory import add_backend_arguments

BASELINE_NAMES = ("flow-balance", "braitenberg", "random", "forward", "bug2", "potential-field")
"""The choices of ``--policy`` (:data:`evofql.baselines.registry.BASELINES`, kept here so that
the parser does not import the agents)."""


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "evaluate", help="evaluate trained runs' final Q-tables greedily (no learning), "
                         "or a baseline policy that needs none")
    parser.add_argument("run_dirs", type=Path, nargs="*", metavar="RUN_DIR",
                        help="training runs' directories (--out of train; several, e.g. a "
                             "shell glob); one not finished (no finished.json) is skipped, "
                             "and said so; or give --policy")
    parser.add_argument("--policy", choices=BASELINE_NAMES, default=None,
                        help="evaluate this baseline instead of a trained run (with --scenario)")
    parser.add_argument("--scenario", default=None,
                        help="the scenario: a shipped name or a scenario file; a baseline's, "
                             "or one a trained run is evaluated in instead of its own (into "
                             "RUN_DIR/evaluation-NAME)")
    parser.add_argument("--episodes", type=int, default=None, help="episodes (default: 20)")
    parser.add_argument("--seed", type=int, default=None,
                        help="seed of the episodes' starts, tie-breaks and random draws "
                             "(default: 0)")
    parser.add_argument("--jitter-xy", type=float, default=None, metavar="METRES",
                        help="start positions within this radius (default: the scenario's "
                             "start.jitter, else 0.1)")
    parser.add_argument("--jitter-yaw", type=float, default=None, metavar="DEGREES",
                        help="start headings within ± this (default: the scenario's, else 10)")
    parser.add_argument("--success", choices=("scenario", "disc"), default=None,
                        help="what an episode must reach: the scenario's success rule "
                             "(default) or the target disc itself (the maze's rule is 10 %% "
                             "of the initial distance)")
    parser.add_argument("--learning", choices=("frozen", "online"), default=None,
                        help="a trained FQL table frozen (default: epsilon 0, no learning) or "
                             "'online': epsilon 0 with the updates of training on within "
                             "each episode, from the trained table at every start "
                             "(writes RUN_DIR/evaluation-online)")
    parser.add_argument("--out", type=Path, default=None,
                        help="where to write the results (default: RUN_DIR/evaluation, "
                             "RUN_DIR/evaluation-SCENARIO with --scenario, or "
                             "evaluations/POLICY-SCENARIO for a baseline); a single RUN_DIR")
    parser.add_argument("--workers", type=int, default=1,
                        help="runs evaluated at once, each in a process of its own (default: "
                             "1, one after another in this process); the files are the same "
                             "whatever the number")
    parser.add_argument("--force", action="store_true",
                        help="evaluate again the runs already evaluated with these episodes, "
                             "seed and jitter (by default they are skipped: the command "
                             "resumes)")
    add_backend_arguments(parser)
    add_plan_config_arguments(parser, "evaluation's settings", "EvaluationOptions",
                              "num_episodes=40")
    parser.set_defaults(run=run)


def _resolve_settings(args) -> None:
    """Fill the flags not given from ``--config``'s and ``--set``'s evaluation settings, else
    the defaults (:class:`~evofql.experiments.evaluations.EvaluationOptions`), each over the
    one before: the commands below read the flags."""
    from evofql.experiments.evaluations import EvaluationOptions

    options, _ = settings_given(EvaluationOptions, EvaluationOptions(), args,
                                "evaluation settings",
                                fixed=("in_scenario", "backend", "coppeliasim"))
    given = {"episodes": options.num_episodes, "seed": options.seed,
             "jitter_xy": options.jitter_xy_m, "jitter_yaw": options.jitter_yaw_deg,
             "success": options.success_rule or "scenario", "learning": options.learning}
    for dest, value in given.items():
        if getattr(args, dest) is None:
            setattr(args, dest, value)


def _check_form(args) -> None:
    if args.run_dirs and args.policy is not None:
        raise ValueError("evaluate takes either RUN_DIR or --policy, not both")
    if not args.run_dirs and args.policy is None:
        raise ValueError("evaluate needs RUN_DIR (a trained run) or --policy (a baseline)")
    if args.policy is not None and args.scenario is None:
        raise ValueError(f"--policy {args.policy} needs --scenario (curve, s-curve, maze or "
                         "a scenario file)")
    if args.policy is not None and args.learning != "frozen":
        raise ValueError("--learning online is for a trained run's table; a baseline "
                         "does not learn")


def _baseline(args) -> int:
    """Evaluate the baseline of ``--policy`` in ``--scenario``."""
    from evofql.baselines.registry import make_baseline
    from evofql.environment.navigation_env import NavigationEnv
    from evofql.evaluation.episodes import (
        EPISODES_FILE,
        SUMMARY_FILE,
        evaluate_policy,
        write_evaluation,
    )
    from evofql.experiments.evaluations import EvaluationOptions, evaluation_line
    from evofql.sim.factory import backend_from_args
    from evofql.world.scenario import load_scenario

    scenario = EvaluationOptions.from_args(args).scenario(load_scenario(args.scenario))
    policy = make_baseline(args.policy, seed=args.seed)
    env = NavigationEnv(scenario, backend=backend_from_args(args, scenario))
    out = args.out or Path("evaluations") / f"{args.policy}-{scenario.name}"
    try:
        rows, summary = evaluate_policy(env, policy, num_episodes=args.episodes,
                                        seed=args.seed)
    finally:
        env.close()
    document = write_evaluation(out, rows, summary,
                                {"policy": args.policy, "scenario": args.scenario,
                                 "success": args.success})
    print(evaluation_line(document, kind=args.policy, scenario=scenario.name))
    print(f"wrote {out / EPISODES_FILE} and {out / SUMMARY_FILE}")
    return 0


@contextlib.contextmanager
def _progress(console, total: int, *, disable: bool) -> Iterator[Callable]:
    """Yield the ``on_change`` of :func:`~evofql.experiments.evaluations.evaluate_runs`: a bar of
    the runs settled, with their counts; each failure printed as it happens."""
    from rich.markup import escape
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
    )

    from evofql.experiments.evaluations import FAILED
    progress = Progress(TextColumn("runs"), BarColumn(), MofNCompleteColumn(),
                        TextColumn("{task.fields[status]}"), TimeElapsedColumn(),
                        console=console, disable=disable)
    task = progress.add_task("runs", total=total, status="")
    counts: collections.Counter[str] = collections.Counter()

    def on_change(run) -> None:
        counts[run.status] += 1
        progress.update(task, completed=counts.total(), status=", ".join(
            f"{status} {number}" for status, number in sorted(counts.items())))
        if run.status == FAILED:
            progress.console.print(f"[red]failed[/] {escape(str(run.run_dir))}: "
                                   f"{escape(run.error)}", highlight=False)

    with progress:
        yield on_change


def _run_line(run) -> str:
    """What became of one run, in one line."""
    from evofql.experiments.evaluations import DONE, EVALUATED_BEFORE, NOT_FINISHED, evaluation_line
    from evofql.training.run_dir import RunDir

    if run.status == DONE:
        return f"{run.run_dir}: {evaluation_line(run.document)}"
    if run.status == EVALUATED_BEFORE:
        return f"{run.run_dir}: evaluated before: {evaluation_line(run.document)}"
    if run.status == NOT_FINISHED:
        return f"{run.run_dir}: not finished (no {RunDir.FINISHED}): skipped"
    return f"{run.run_dir}: failed: {run.error}"


def _pooled_line(results) -> str:
    """The runs pooled: success rate over the runs evaluated, and what was left out."""
    from evofql.experiments.evaluations import (
        FAILED,
        NOT_FINISHED,
        SUCCESS_CRITERION,
        pool_evaluations,
    )

    documents = [run.document for run in results if run.document is not None]
    left_out = [f"{sum(run.status == status for run in results)} {what}"
                for status, what in ((NOT_FINISHED, "not finished, skipped"),
                                     (FAILED, "failed"))
                if any(run.status == status for run in results)]
    if not documents:
        return "; ".join(["no run evaluated", *left_out])
    pooled = pool_evaluations(documents)
    return "; ".join([
        f"{pooled.num_runs} runs evaluated: success rate over runs mean "
        f"{pooled.mean_success_rate:.0%}, median {pooled.median_success_rate:.0%}",
        f"{pooled.num_reaching} of {pooled.num_runs} reach the target in ≥ "
        f"{SUCCESS_CRITERION:.0%} of the episodes", *left_out])


def _trained_runs(args) -> int:
    """Evaluate the runs of RUN_DIR ..., skipping those not finished or evaluated before."""
    from rich.console import Console

    from evofql.evaluation.episodes import EPISODES_FILE, SUMMARY_FILE
    from evofql.experiments.evaluations import (
        DONE,
        EVALUATED_BEFORE,
        FAILED,
        EvaluationOptions,
        evaluate_runs,
        evaluation_line,
        plan_evaluations,
    )

    options = EvaluationOptions.from_args(args)
    planned = plan_evaluations(args.run_dirs, options, out=args.out, force=args.force)
    console = Console()
    with _progress(console, len(planned), disable=len(planned) == 1) as on_change:
        results = evaluate_runs(planned, options, workers=args.workers, on_change=on_change)
    failed = any(run.status == FAILED for run in results)
    if len(results) > 1:
        for run in results:
            print(_run_line(run), file=sys.stderr if run.status == FAILED else sys.stdout)
        print(_pooled_line(results))
        return 1 if failed else 0
    (run,) = results
    if run.status == DONE:
        print(evaluation_line(run.document))
        print(f"wrote {run.out / EPISODES_FILE} and {run.out / SUMMARY_FILE}")
    elif run.status == EVALUATED_BEFORE:
        print(f"{run.run_dir}: evaluated before with these episodes, seed and jitter "
              f"(--force evaluates it again): {evaluation_line(run.document)}")
    else:
        print(_run_line(run), file=sys.stderr if failed else sys.stdout)
    return 1 if failed else 0


def run(args) -> int:
    _resolve_settings(args)
    _check_form(args)
    return _trained_runs(args) if args.run_dirs else _baseline(args)

"""``evofql bench actors``: attempts per second of a training run with N actors against one
robot, on this machine, in one run.

The same run (preset, scenario, seed, budget) is trained with one robot (the one-robot
:class:`~evofql.learners.fql.run.TrainingRun`, what ``evofql train`` runs without
``--actors``) and with ``--actors N`` (:class:`~evofql.learners.fql.actors.ActorsTrainingRun`),
in the order 1, N, N, 1 so that a load that drifts over the bench weighs on both alike; the
wall time of each run includes everything a user waits for (the actors' processes starting
and building their scenes). Reported: attempts and control steps per second of each, and
their ratios (N actors over one robot; the target with 2 actors on a 2-core machine is
≥ 1.8×). The runs learn differently (N actors explore N attempts from one table), so their
attempts differ in length: steps per second is the fairer measure of throughput, attempts
per second the one a user sees.
"""

from __future__ import annotations

import json
import tempfile
import time
from pathlib import Path

from evofql.learners.fql.actors import ActorsTrainingRun
from evofql.learners.fql.presets import preset_config
from evofql.learners.fql.run import TrainingRun
from evofql.training.files import write_atomic

TARGET_RATIO = 1.8
"""Attempts per second with 2 actors over one robot, on 2 cores."""


def measure(*, preset: str, scenario: str, attempts: int, time_limit_s: float, seed: int,
            actors: int) -> dict[str, float]:
    """Attempts and steps per second with one robot and with ``actors`` actors (module
    docstring), and their ratios."""
    totals = {1: [0.0, 0, 0], actors: [0.0, 0, 0]}
    with tempfile.TemporaryDirectory() as scratch:
        for k, n in enumerate((1, actors, actors, 1)):
            config = preset_config(preset, scenario=scenario, seed=seed, num_attempts=attempts,
                                   time_limit_s=time_limit_s, actors=n)
            run_class = TrainingRun if n == 1 else ActorsTrainingRun
            started = time.perf_counter()
            training = run_class(config, Path(scratch) / f"run-{k}")
            training.run()
            totals[n][0] += time.perf_counter() - started
            totals[n][1] += len(training.rows)
            totals[n][2] += sum(int(row["num_steps"]) for row in training.rows)
    rates = {n: (done / seconds, steps / seconds) for n, (seconds, done, steps) in
             totals.items()}
    return {"actors": actors, "attempts_per_s_one": rates[1][0],
            "steps_per_s_one": rates[1][1], "attempts_per_s_actors": rates[actors][0],
            "steps_per_s_actors": rates[actors][1],
            "attempts_ratio": rates[actors][0] / rates[1][0],
            "steps_ratio": rates[actors][1] / rates[1][1]}


def run(args) -> int:
    figures = measure(preset=args.preset, scenario=args.scenario, attempts=args.attempts,
                      time_limit_s=args.time_limit, seed=args.seed, actors=args.actors)
    n = figures["actors"]
    print(f"{args.preset} on {args.scenario}, {args.attempts} attempts of at most "
          f"{args.time_limit:g} s, each run twice (1, {n}, {n}, 1)")
    print(f"one robot: {figures['attempts_per_s_one']:.2f} attempts/s, "
          f"{figures['steps_per_s_one']:.0f} steps/s")
    print(f"{n} actors: {figures['attempts_per_s_actors']:.2f} attempts/s, "
          f"{figures['steps_per_s_actors']:.0f} steps/s")
    verdict = "meets" if figures["attempts_ratio"] >= TARGET_RATIO else "misses"
    print(f"ratio: {figures['attempts_ratio']:.2f}x the attempts per second "
          f"({verdict} the {TARGET_RATIO}x target for 2 actors on 2 cores), "
          f"{figures['steps_ratio']:.2f}x the steps per second")
    if args.json is not None:
        document = {**figures, "preset": args.preset, "scenario": args.scenario,
                    "attempts": args.attempts, "time_limit_s": args.time_limit,
                    "seed": args.seed}
        write_atomic(args.json, json.dumps(document, indent=1) + "\n")
    return 0


def register(subparsers) -> None:
    """Add ``actors`` to ``evofql bench``."""
    parser = subparsers.add_parser(
        "actors", help="attempts per second with N actors against one robot")
    parser.add_argument("--actors", type=int, default=2, help="actors (default: 2)")
    parser.add_argument("--preset", default="tuned", help="preset (default: tuned)")
    parser.add_argument("--scenario", default="curve", help="scenario name or file")
    parser.add_argument("--attempts", type=int, default=40, help="attempts (default: 40)")
    parser.add_argument("--time-limit", type=float, default=10.0, metavar="SECONDS",
                        help="simulated seconds per attempt (default: 10)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", type=Path, default=None, metavar="PATH",
                        help="also write the figures as JSON to PATH (e.g. results/speed/"
                             "actors.json, which docs/speed.md is generated from)")
    parser.set_defaults(run=run)

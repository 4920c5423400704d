"""``evofql bench actors``: attempts per second of a training run with N actors against one
robot, and against N one-robot runs at once, on this machine, in one run.

The same run (preset, scenario, seed, budget) is trained with one robot (the one-robot
:class:`~evofql.learners.fql.run.TrainingRun`, what ``evofql train`` runs without
``--actors``), with ``--actors N`` (:class:`~evofql.learners.fql.actors.ActorsTrainingRun`
in rounds, or :class:`~evofql.learners.fql.lockstep.LockstepTrainingRun` with
``--actor-updates lockstep``), and as N copies of the one-robot run in N processes at once
(the peer: what N cores of this machine give N independent robots, with no learner to
share); in the order 1, N, copies, copies, N, 1 so that a load that drifts over the bench
weighs on all alike. The wall time of each includes everything a user waits for (the actors'
processes starting and building their scenes). Reported: attempts and control steps per
second of each, and the ratios of N actors to one robot (the target with 2 actors on a
2-core machine is ≥ 1.8×) and to the copies (how much of the machine's own parallelism the
shared learner keeps). The actors learn differently (N robots from one table), so their
attempts differ in length: steps per second is the fairer measure of throughput, attempts
per second the one a user sees.
"""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import json
import multiprocessing
import tempfile
import time
from pathlib import Path
from typing import Any

from evofql.learners.fql.actors import ActorsTrainingRun
from evofql.learners.fql.config import ACTOR_UPDATES, TrainConfig
from evofql.learners.fql.lockstep import LockstepTrainingRun
from evofql.learners.fql.presets import preset_config
from evofql.learners.fql.run import TrainingRun
from evofql.training.files import write_atomic

TARGET_RATIO = 1.8
"""Attempts per second with 2 actors over one robot, on 2 cores."""


def measure(*, preset: str, scenario: str, attempts: int, time_limit_s: float, seed: int,
            actors: int, actor_updates: str = "lockstep") -> dict[str, Any]:
    """Attempts and steps per second with one robot, with ``actors`` actors and with
    ``actors`` copies of the one-robot run at once (module docstring), and their ratios."""
    totals = {kind: [0.0, 0, 0] for kind in ("one", "actors", "copies")}
    with tempfile.TemporaryDirectory() as scratch:
        for k, kind in enumerate(("one", "actors", "copies", "copies", "actors", "one")):
            config = preset_config(preset, scenario=scenario, seed=seed, num_attempts=attempts,
                                   time_limit_s=time_limit_s)
            out = Path(scratch) / f"run-{k}"
            started = time.perf_counter()
            if kind == "copies":
                rows = _copies(config, out, actors)
            else:
                if kind == "actors":
                    config = dataclasses.replace(config, actors=actors,
                                                 actor_updates=actor_updates)
                run_class = (TrainingRun if kind == "one" else LockstepTrainingRun
                             if actor_updates == "lockstep" else ActorsTrainingRun)
                training = run_class(config, out)
                training.run()
                rows = training.rows
            totals[kind][0] += time.perf_counter() - started
            totals[kind][1] += len(rows)
            totals[kind][2] += sum(int(row["num_steps"]) for row in rows)
    rates = {kind: (done / seconds, steps / seconds)
             for kind, (seconds, done, steps) in totals.items()}
    return {"actors": actors, "actor_updates": actor_updates,
            "attempts_per_s_one": rates["one"][0], "steps_per_s_one": rates["one"][1],
            "attempts_per_s_actors": rates["actors"][0],
            "steps_per_s_actors": rates["actors"][1],
            "attempts_per_s_copies": rates["copies"][0],
            "steps_per_s_copies": rates["copies"][1],
            "attempts_ratio": rates["actors"][0] / rates["one"][0],
            "steps_ratio": rates["actors"][1] / rates["one"][1],
            "copies_steps_ratio": rates["copies"][1] / rates["one"][1],
            "steps_of_copies": rates["actors"][1] / rates["copies"][1]}


def _copies(config: TrainConfig, out: Path, count: int) -> list[dict[str, Any]]:
    """The rows of ``count`` one-robot runs of ``config``, each in a process of its own, all
    at once."""
    context = multiprocessing.get_context("spawn")
    with cf.ProcessPoolExecutor(count, mp_context=context) as pool:
        futures = [pool.submit(_one_robot, config.to_dict(), out / f"copy-{i}")
                   for i in range(count)]
        return [row for future in futures for row in future.result()]


def _one_robot(config: dict[str, Any], out: Path) -> list[dict[str, Any]]:
    training = TrainingRun(TrainConfig.from_dict(config), out)
    training.run()
    return training.rows


def run(args) -> int:
    figures = measure(preset=args.preset, scenario=args.scenario, attempts=args.attempts,
                      time_limit_s=args.time_limit, seed=args.seed, actors=args.actors,
                      actor_updates=args.actor_updates)
    n = figures["actors"]
    print(f"{args.preset} on {args.scenario}, {args.attempts} attempts of at most "
          f"{args.time_limit:g} s, each run twice (1, {n} actors, {n} copies, the same "
          "backwards)")
    print(f"one robot: {figures['attempts_per_s_one']:.2f} attempts/s, "
          f"{figures['steps_per_s_one']:.0f} steps/s")
    print(f"{n} actors ({args.actor_updates}): {figures['attempts_per_s_actors']:.2f} "
          f"attempts/s, {figures['steps_per_s_actors']:.0f} steps/s")
    print(f"{n} one-robot runs at once: {figures['attempts_per_s_copies']:.2f} attempts/s, "
          f"{figures['steps_per_s_copies']:.0f} steps/s ({figures['copies_steps_ratio']:.2f}x "
          f"one robot's; the actors {figures['steps_of_copies']:.0%} of theirs)")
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
    parser.add_argument("--actor-updates", choices=ACTOR_UPDATES, default="lockstep",
                        help="how the actors share the table (train --actor-updates; "
                             "default: lockstep)")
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

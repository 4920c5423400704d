"""``evofql bench layouts``: what drawing a new layout every attempt costs, against the attempts.

A run that draws its layouts (``evofql train --layouts ...``) builds a new world at every
reset: it generates the layout (:func:`evofql.world.layouts.generate_layout`, with its reach
check) and the simulator rebuilds its scene and renderer for it. The bound: that costs at
most :data:`SWITCH_SHARE_BOUND` (5 %) of a typical attempt's wall time.

Measured in one run, on the same machine and at the same time:

- **generate**: wall seconds of :func:`~evofql.world.layouts.generate_layout` for each of
  ``--layouts`` layouts drawn from the train split of every family (memo cleared, so each is
  built from scratch);
- **switch**: wall seconds of the reset into each of them of a real environment (the
  simulator's rebuild, the start pose and the first frame);
- **attempt**: wall seconds of each of ``--attempts`` attempts of a real training run of the
  ``evofql`` preset that draws its layouts (the scenario's full time limit; the attempt's
  steps, its learning and its files), a new layout each attempt: the "typical attempt".

Reported: the medians and 10–90 % spread of each, and the share (generate + switch) /
attempt of the medians, with the bound's verdict.
"""

from __future__ import annotations

import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from evofql.bench.timing import print_parts
from evofql.environment.rollout import AttemptResult, Callback
from evofql.environment.settings import EnvSettings, make_env
from evofql.learners.fql.presets import preset_config
from evofql.learners.fql.run import TrainingRun
from evofql.world import layouts

SWITCH_SHARE_BOUND = 0.05
"""The most a layout switch (generation and the simulator's rebuild) may cost, as a share of
a typical attempt's wall time."""


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "layouts", help="the cost of a new layout at every attempt, against the attempts")
    parser.add_argument("--layouts", type=int, default=40,
                        help="layouts generated and switched to (default: 40)")
    parser.add_argument("--attempts", type=int, default=20,
                        help="attempts of the training run that gives the typical attempt "
                             "(default: 20)")
    parser.add_argument("--seed", type=int, default=0)
    parser.set_defaults(run=run)


@dataclass(frozen=True)
class LayoutCosts:
    """Seconds of each layout's generation and switch, and of each attempt."""

    generate_s: np.ndarray
    switch_s: np.ndarray
    attempt_s: np.ndarray

    @property
    def switch_share(self) -> float:
        """(median generate + median switch) / median attempt."""
        return float((np.median(self.generate_s) + np.median(self.switch_s))
                     / np.median(self.attempt_s))


class _AttemptClock(Callback):
    """Wall seconds of each attempt, from its start to its end as the run's callbacks see it
    (after the run wrote its files); the reset before it is the switch, timed on its own."""

    def __init__(self) -> None:
        self.seconds: list[float] = []
        self._started = 0.0

    def on_attempt_start(self, attempt, observation, info) -> None:
        self._started = time.perf_counter()

    def on_attempt_end(self, result: AttemptResult) -> None:
        self.seconds.append(time.perf_counter() - self._started)


def measure(num_layouts: int, num_attempts: int, *, seed: int = 0) -> LayoutCosts:
    """Time ``num_layouts`` generations and switches and ``num_attempts`` attempts."""
    if num_layouts < 4 or num_attempts < 4:
        raise ValueError(f"--layouts and --attempts must be at least 4, got {num_layouts} "
                         f"and {num_attempts}")
    rng = np.random.default_rng(seed)
    drawn = [(str(rng.choice(layouts.FAMILIES)),
              int(rng.integers(layouts.SPLITS["train"].start, layouts.SPLITS["train"].stop)))
             for _ in range(num_layouts)]
    generate, scenarios = [], []
    for family, layout_seed in drawn:
        layouts.generate_layout.cache_clear()
        started = time.perf_counter()
        scenarios.append(layouts.generate_layout(family, layout_seed))
        generate.append(time.perf_counter() - started)
    config = preset_config("evofql", seed=seed, num_attempts=num_attempts,
                           layouts=",".join(layouts.FAMILIES))
    env = make_env(EnvSettings.of(config))
    switch = []
    try:
        env.reset(seed=seed)  # the GL context, outside the timing
        for index, scenario in enumerate(scenarios):
            started = time.perf_counter()
            env.reset(seed=index, options={"scenario": scenario})
            switch.append(time.perf_counter() - started)
    finally:
        env.close()
    clock = _AttemptClock()
    with tempfile.TemporaryDirectory(prefix="evofql-bench-layouts-") as scratch:
        TrainingRun(config, Path(scratch)).run([clock])
    return LayoutCosts(np.array(generate), np.array(switch), np.array(clock.seconds))


def run(args) -> int:
    from rich.console import Console

    costs = measure(args.layouts, args.attempts, seed=args.seed)
    console = Console()
    print_parts(f"a new layout every attempt: {args.layouts} layouts, {args.attempts} "
                "attempts of a training run (evofql preset) that draws them",
                {"generate": costs.generate_s, "switch": costs.switch_s,
                 "attempt": costs.attempt_s}, console)
    verdict = "within" if costs.switch_share <= SWITCH_SHARE_BOUND else "beyond"
    console.print(f"a layout (generate + switch) costs {costs.switch_share:.1%} of the median "
                  f"attempt ({verdict} the {SWITCH_SHARE_BOUND:.0%} bound)")
    return 0

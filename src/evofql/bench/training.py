"""``evofql bench training``: where the time of a real training run goes, against the control
step that ``evofql bench step`` times, both in this process.

A real :class:`~evofql.learners.fql.run.TrainingRun` (the preset and scenario given, its files
written after every attempt into a temporary directory, as ``evofql train`` writes them) is
clocked by a callback into three parts: the **steps** (from one step to the next: the env
step, the perception, the FQL update and the loop), the **attempt ends** (from an attempt's
last step until the run has written its files: the evolution, the trajectory, the rows, the
Q-table and the checkpoint) and the **attempt starts** (from there to the next attempt's
first step: the reset of the scene and the start record). Its milliseconds per step are the
three parts' sum over its steps, the mean, as a long run pays it; the run's set-up and end
(building the scene, compiling, the summary: once a run) are reported apart, in seconds.

The peer is :func:`evofql.bench.step.timed_rollout`'s loop (the same rollout, no files, no
resets counted), of the run's perception, timed in blocks between the run's attempts (the
run paused, off its clock) so that both see the same load of a shared machine. The **gap**
is the run's ms per step over the peer's mean total per step, less one: what files, resets,
the trajectory's record and garbage collection add to a step. The target is a gap of at
most 15 %.
"""

from __future__ import annotations

import json
import tempfile
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from evofql.environment.rollout import AttemptResult, Callback, Step
from evofql.learners.fql.presets import preset_config
from evofql.learners.fql.run import TrainingRun
from evofql.training.files import write_atomic

GAP_TARGET = 0.15
"""The bound on the gap: a real run's step at most 15 % dearer than the bare loop's."""


class RunClock(Callback):
    """The wall seconds of a run's steps, attempt ends and attempt starts (module docstring);
    after every ``block`` attempts it calls ``peer()`` off the clock."""

    def __init__(self, block: int, peer) -> None:
        self.block, self.peer = block, peer
        self.steps: list[float] = []
        self.ends: list[float] = []
        self.starts: list[float] = []
        self.paused = 0.0
        """Seconds spent in ``peer()``, not the run's."""
        self._last = time.perf_counter()
        self._ended: float | None = None

    def on_attempt_start(self, attempt, observation, info) -> None:
        self._last = time.perf_counter()

    def on_step(self, step: Step) -> None:
        now = time.perf_counter()
        if self._ended is not None:  # the first step of an attempt: its start is behind us
            self.starts.append(self._last - self._ended)
            self._ended = None
        self.steps.append(now - self._last)
        self._last = now

    def on_attempt_end(self, result: AttemptResult) -> None:
        now = time.perf_counter()
        self.ends.append(now - self._last)
        if result.attempt % self.block == 0:
            self.peer()
            self.paused += time.perf_counter() - now
        self._ended = time.perf_counter()


@dataclass(frozen=True)
class TrainingTiming:
    """What :func:`measure` found; milliseconds per control step unless named otherwise."""

    preset: str
    scenario: str
    num_attempts: int
    num_steps: int
    run_ms: float
    """The steps, attempt ends and attempt starts over the steps (mean)."""
    steps_ms: float
    """Of which the steps (mean interval from one step to the next)."""
    ends_ms: float
    """The attempt ends, spread over the steps."""
    starts_ms: float
    """The attempt starts (resets), spread over the steps."""
    setup_s: float
    """The run's wall time that none of the three holds: its set-up and end, once (s)."""
    peer_ms: float
    """The bare loop's mean total per step (``bench step``), timed between the run's blocks."""
    gap: float
    """run_ms / peer_ms − 1."""
    end_ms_per_attempt: float
    """Mean time of one attempt end (ms)."""
    start_ms_per_attempt: float
    """Mean time of one attempt start (ms)."""

    @property
    def within_target(self) -> bool:
        return self.gap <= GAP_TARGET


def measure(*, preset: str, scenario: str, attempts: int, time_limit_s: float, seed: int,
            blocks: int, peer_steps: int) -> TrainingTiming:
    """A ``preset`` run of ``attempts`` attempts on ``scenario``, paused after each of
    ``blocks`` blocks of attempts for ``peer_steps`` steps of the bare loop; see the module
    docstring."""
    from evofql.bench.step import timed_rollout

    config = preset_config(preset, scenario=scenario, seed=seed, num_attempts=attempts,
                           time_limit_s=time_limit_s)
    peer_totals: list[float] = []

    def peer() -> None:
        clock = timed_rollout(scenario, peer_steps, seed + len(peer_totals),
                              perception=config.perception)
        peer_totals.extend(float(t[0]) for t in clock.parts["total"])

    clock = RunClock(max(1, attempts // blocks), peer)
    with tempfile.TemporaryDirectory() as scratch:
        started = time.perf_counter()
        TrainingRun(config, Path(scratch) / "run").run(callbacks=[clock])
        run_seconds = time.perf_counter() - started - clock.paused
    steps = len(clock.steps)
    per_step = 1e3 / steps
    steps_ms, ends_ms, starts_ms = (sum(clock.steps) * per_step, sum(clock.ends) * per_step,
                                    sum(clock.starts) * per_step)
    run_ms = steps_ms + ends_ms + starts_ms
    peer_ms = float(np.mean(peer_totals)) * 1e3
    return TrainingTiming(
        preset=preset, scenario=scenario, num_attempts=attempts, num_steps=steps,
        run_ms=run_ms, steps_ms=steps_ms, ends_ms=ends_ms, starts_ms=starts_ms,
        setup_s=run_seconds - run_ms * steps / 1e3, peer_ms=peer_ms,
        gap=run_ms / peer_ms - 1,
        end_ms_per_attempt=float(np.mean(clock.ends)) * 1e3,
        start_ms_per_attempt=float(np.mean(clock.starts)) * 1e3 if clock.starts else 0.0)


def run(args) -> int:
    from rich.console import Console
    from rich.table import Table

    timing = measure(preset=args.preset, scenario=args.scenario, attempts=args.attempts,
                     time_limit_s=args.time_limit, seed=args.seed, blocks=args.blocks,
                     peer_steps=args.peer_steps)
    table = Table(title=f"a real training run ({timing.preset}, {timing.scenario}, "
                        f"{timing.num_attempts} attempts, {timing.num_steps} steps) against "
                        "the bare loop of bench step, ms per step, wall time")
    table.add_column("part")
    table.add_column("ms / step", justify="right")
    for name, value in (("steps", timing.steps_ms), ("attempt ends (files, evolution)",
                                                     timing.ends_ms),
                        ("attempt starts (resets)", timing.starts_ms),
                        ("the run, in all", timing.run_ms),
                        ("bench step's loop (peer)", timing.peer_ms)):
        table.add_row(name, f"{value:.3f}")
    console = Console(width=120)
    console.print(table)
    verdict = "within" if timing.within_target else "beyond"
    console.print(f"gap: {timing.gap:+.1%} ({verdict} the {GAP_TARGET:.0%} target); an "
                  f"attempt end takes {timing.end_ms_per_attempt:.1f} ms, a start "
                  f"{timing.start_ms_per_attempt:.1f} ms; the run's set-up and end, once, "
                  f"{timing.setup_s:.1f} s")
    if args.json is not None:
        document = {**asdict(timing), "within_target": timing.within_target,
                    "time_limit_s": args.time_limit, "seed": args.seed, "blocks": args.blocks}
        write_atomic(args.json, json.dumps(document, indent=1) + "\n")
    return 0


def register(subparsers) -> None:
    """Add ``training`` to ``evofql bench``."""
    parser = subparsers.add_parser(
        "training", help="a real training run's ms per step against bench step's loop")
    parser.add_argument("--preset", default="tuned", help="preset (default: tuned)")
    parser.add_argument("--scenario", default="curve", help="scenario name or file")
    parser.add_argument("--attempts", type=int, default=60, help="attempts (default: 60)")
    parser.add_argument("--time-limit", type=float, default=20.0, metavar="SECONDS",
                        help="simulated seconds per attempt (default: 20)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--blocks", type=int, default=4,
                        help="blocks of attempts, each followed by the peer (default: 4)")
    parser.add_argument("--peer-steps", type=int, default=300, metavar="STEPS",
                        help="steps of the bare loop after each block (default: 300)")
    parser.add_argument("--json", type=Path, default=None, metavar="PATH",
                        help="also write the figures as JSON to PATH (e.g. results/speed/"
                             "training.json, which docs/speed.md is generated from)")
    parser.set_defaults(run=run)

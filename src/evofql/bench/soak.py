"""``evofql bench soak``: a long training run in one process, watched for growth.

A 500-attempt run (the default) must show no growth of memory (the
resident set size at the end within 10 % of that at attempt 50) nor of the time per control
step. The run is a real :class:`~evofql.learners.fql.run.TrainingRun` (preset ``tuned``, R1,
with the evolutionary correction), writing its files after every attempt as ``evofql
train`` does, into a temporary directory unless ``--out`` is given; attempts are cut short
(``--time-limit``, 5 simulated seconds by default) so that 500 of them take minutes, not
hours. With ``--layouts`` every attempt draws a new generated layout
(:mod:`evofql.world.layouts`), so that ``--attempts 1000`` watches the memory over 1 000
layout switches.

Reported, early against late, measured in the same run: the RSS after the baseline
attempt (50, or the middle attempt of a run shorter than 100) and after the last; the median
wall time per control step over attempts 2 to the baseline (attempt 1 compiles the flow
kernels) and over as many last attempts, each also in units of its peer, a bare render of
the env's scene timed after every attempt (so that a machine busier late than early does
not read as growth: the verdict is on the ratio of those); and the median time the run
takes between an attempt's last step and the next attempt (the evolutionary correction and
writing the attempt's files: the rows are appended, the checkpoint holds the archive bounded
to the tables eq. (7) breeds from and the lengths of the appended files, so neither grows
with the number of attempts), with its slope over the attempts after the baseline, and the
checkpoint's size and its slope.
"""

from __future__ import annotations

import json
import math
import tempfile
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from evofql.environment.rollout import AttemptResult, Callback, Step
from evofql.learners.fql.presets import preset_config
from evofql.learners.fql.run import TrainingRun
from evofql.training.files import write_atomic
from evofql.training.run_dir import RunDir

RSS_TOLERANCE = 0.10
"""The bound on memory growth: the final RSS within 10 % of the baseline's."""


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "soak", help="a long training run in one process: memory and time per step over it")
    parser.add_argument("--attempts", type=int, default=500, help="attempts (default: 500)")
    parser.add_argument("--time-limit", type=float, default=5.0, metavar="SECONDS",
                        help="simulated seconds per attempt (default: 5)")
    parser.add_argument("--scenario", default="curve", help="scenario name or file")
    parser.add_argument("--layouts", default=None, metavar="FAMILIES",
                        help="draw a new layout of these comma-separated families every "
                             "attempt instead (e.g. corridor,rooms,pillars,maze: one layout "
                             "switch per attempt)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=None,
                        help="keep the run's files here (default: a temporary directory)")
    parser.add_argument("--json", type=Path, default=None, metavar="PATH",
                        help="also write the report as JSON to PATH")
    parser.set_defaults(run=run)


def resident_set_bytes() -> int:
    """The resident set size of this process now (bytes)."""
    import psutil  # a dependency of dask.distributed

    return int(psutil.Process().memory_info().rss)


def baseline_attempt(num_attempts: int) -> int:
    """Attempt 50, or the middle attempt of a run shorter than 100 attempts."""
    return 50 if num_attempts >= 100 else max(1, num_attempts // 2)


PEER_REPEATS = 5
"""Bare renders timed after each attempt (their median is the attempt's peer time)."""


class SoakMonitor(Callback):
    """Per attempt: the RSS at its end, the wall seconds of each of its steps, the seconds
    from its last step to its end as the run's callbacks see it (the run's own bookkeeping),
    and the median seconds of :data:`PEER_REPEATS` calls of ``peer``.

    It must come after the :class:`~evofql.learners.fql.run.TrainingRun` among the callbacks,
    so that an attempt's end is seen after the run wrote its files.
    """

    def __init__(self, peer: Callable[[], object], checkpoint: Path | None = None) -> None:
        self.peer = peer
        self.checkpoint = checkpoint
        self.checkpoint_bytes: dict[int, int] = {}
        self.rss_bytes: dict[int, int] = {}
        self.step_seconds: dict[int, list[float]] = {}
        self.bookkeeping_seconds: dict[int, float] = {}
        self.peer_seconds: dict[int, float] = {}
        self._last = 0.0

    def on_attempt_start(self, attempt, observation, info) -> None:
        self.step_seconds[attempt] = []
        self._last = time.perf_counter()

    def on_step(self, step: Step) -> None:
        now = time.perf_counter()
        self.step_seconds[step.attempt].append(now - self._last)
        self._last = now

    def on_attempt_end(self, result: AttemptResult) -> None:
        self.bookkeeping_seconds[result.attempt] = time.perf_counter() - self._last
        self.rss_bytes[result.attempt] = resident_set_bytes()
        if self.checkpoint is not None:
            self.checkpoint_bytes[result.attempt] = self.checkpoint.stat().st_size
        seconds = []
        for _ in range(PEER_REPEATS):
            started = time.perf_counter()
            self.peer()
            seconds.append(time.perf_counter() - started)
        self.peer_seconds[result.attempt] = float(np.median(seconds))


@dataclass(frozen=True)
class SoakReport:
    """What :func:`soak` measured; times in milliseconds, memory in MiB."""

    num_attempts: int
    num_steps: int
    wall_s: float
    baseline_attempt: int
    rss_baseline_mib: float
    rss_end_mib: float
    rss_growth: float
    """(end − baseline) / baseline."""
    rss_within_tolerance: bool
    """Whether ``rss_growth`` is at most :data:`RSS_TOLERANCE`."""
    step_ms_early: float
    """Median wall time per control step over attempts 2 .. baseline."""
    step_ms_late: float
    """The same over as many last attempts."""
    step_ratio: float
    """late / early."""
    peer_ms_early: float
    """Median time of the peer (a bare render of the scene) after attempts 2 .. baseline."""
    peer_ms_late: float
    relative_step_ratio: float
    """(step_ms_late / peer_ms_late) / (step_ms_early / peer_ms_early): the growth of the
    time per step with the machine's speed taken out."""
    bookkeeping_ms_early: float
    """Median time from an attempt's last step to the next (evolution and files), early."""
    bookkeeping_ms_late: float
    bookkeeping_ms_per_1000: float
    """Least-squares slope of that time over the attempts after the baseline, ms per 1000
    attempts: 0 for a cost per attempt that does not grow with the run."""
    checkpoint_kib_end: float
    """The checkpoint's size after the last attempt."""
    checkpoint_kib_per_1000: float
    """Least-squares slope of the checkpoint's size over the attempts after the baseline,
    KiB per 1000 attempts."""

    def to_json(self) -> str:
        return json.dumps(asdict(self), indent=1)


def soak(num_attempts: int, *, time_limit_s: float, scenario: str = "curve", seed: int = 0,
         out: Path | None = None, layouts: str | None = None) -> SoakReport:
    """Run ``num_attempts`` training attempts in this process and report growth; with
    ``layouts`` (comma-separated families) each attempt in a new layout."""
    if num_attempts < 4:
        raise ValueError(f"--attempts must be at least 4, got {num_attempts}")
    if not (math.isfinite(time_limit_s) and time_limit_s > 0):
        raise ValueError(f"--time-limit must be a positive number of seconds, got {time_limit_s}")
    config = preset_config("tuned", scenario=scenario, seed=seed, num_attempts=num_attempts,
                           time_limit_s=time_limit_s, layouts=layouts)
    with tempfile.TemporaryDirectory(prefix="evofql-soak-") as scratch:
        started = time.perf_counter()
        training = TrainingRun(config, out or Path(scratch))
        monitor = SoakMonitor(peer=lambda: training.env.backend.camera_frame(),
                              checkpoint=training.run_dir.file(RunDir.CHECKPOINT))
        training.run([monitor])
        wall = time.perf_counter() - started
    base = baseline_attempt(num_attempts)
    window = max(1, base - 1)
    early = range(2, base + 1)
    late = range(num_attempts - window + 1, num_attempts + 1)

    def median_ms(values) -> float:
        return float(np.median(np.asarray(list(values)))) * 1e3

    def steps_of(attempts) -> list[float]:
        return [s for a in attempts for s in monitor.step_seconds[a]]

    after = np.arange(base, num_attempts + 1)

    def slope_per_1000(values: dict[int, float]) -> float:
        return float(np.polyfit(after, [values[a] for a in after], 1)[0]) * 1000

    rss_base, rss_end = monitor.rss_bytes[base], monitor.rss_bytes[num_attempts]
    growth = (rss_end - rss_base) / rss_base
    step_early, step_late = median_ms(steps_of(early)), median_ms(steps_of(late))
    peer_early = median_ms(monitor.peer_seconds[a] for a in early)
    peer_late = median_ms(monitor.peer_seconds[a] for a in late)
    return SoakReport(
        num_attempts=num_attempts,
        num_steps=sum(len(s) for s in monitor.step_seconds.values()),
        wall_s=wall, baseline_attempt=base,
        rss_baseline_mib=rss_base / 2**20, rss_end_mib=rss_end / 2**20, rss_growth=growth,
        rss_within_tolerance=growth <= RSS_TOLERANCE,
        step_ms_early=step_early, step_ms_late=step_late, step_ratio=step_late / step_early,
        peer_ms_early=peer_early, peer_ms_late=peer_late,
        relative_step_ratio=(step_late / peer_late) / (step_early / peer_early),
        bookkeeping_ms_early=median_ms(monitor.bookkeeping_seconds[a] for a in early),
        bookkeeping_ms_late=median_ms(monitor.bookkeeping_seconds[a] for a in late),
        bookkeeping_ms_per_1000=slope_per_1000(monitor.bookkeeping_seconds) * 1e3,
        checkpoint_kib_end=monitor.checkpoint_bytes[num_attempts] / 2**10,
        checkpoint_kib_per_1000=slope_per_1000(monitor.checkpoint_bytes) / 2**10,
    )


def run(args) -> int:
    report = soak(args.attempts, time_limit_s=args.time_limit, scenario=args.scenario,
                  seed=args.seed, out=args.out, layouts=args.layouts)
    verdict = "within" if report.rss_within_tolerance else "beyond"
    where = (f"a new layout of {args.layouts} every attempt" if args.layouts
             else f"in {args.scenario}")
    print(f"soak: {report.num_attempts} attempts, {report.num_steps} steps in one process, "
          f"{where}, {report.wall_s:.0f} s")
    print(f"memory: RSS {report.rss_baseline_mib:.1f} MiB after attempt "
          f"{report.baseline_attempt}, {report.rss_end_mib:.1f} MiB after attempt "
          f"{report.num_attempts}: {report.rss_growth:+.1%} ({verdict} the "
          f"{RSS_TOLERANCE:.0%} bound)")
    print(f"time per step: median {report.step_ms_early:.2f} ms over attempts 2-"
          f"{report.baseline_attempt}, {report.step_ms_late:.2f} ms over the last "
          f"{report.baseline_attempt - 1}: {report.step_ratio:.2f}x; its peer, a bare render, "
          f"{report.peer_ms_early:.2f} ms and {report.peer_ms_late:.2f} ms: "
          f"{report.relative_step_ratio:.2f}x relative to the peer")
    print(f"between attempts (evolution, files): median {report.bookkeeping_ms_early:.1f} ms "
          f"early, {report.bookkeeping_ms_late:.1f} ms late, slope "
          f"{report.bookkeeping_ms_per_1000:+.1f} ms per 1000 attempts")
    print(f"checkpoint: {report.checkpoint_kib_end:.1f} KiB after attempt "
          f"{report.num_attempts}, slope {report.checkpoint_kib_per_1000:+.1f} KiB per 1000 "
          "attempts")
    if args.json is not None:

        write_atomic(args.json, report.to_json() + "\n")
    return 0

"""``evofql bench sweep``: runs per hour of an experiment sweep on 1 and on 2 workers.

The same batch of short training runs (preset ``tuned``, R1 with evolution, scenario 1,
seeds 0…n−1) is done on a local process pool of each size in ``--workers``, in a fresh
temporary directory each time, through the same code path as ``evofql reproduce``
(:func:`~evofql.experiments.executor.run_jobs`). The wall time includes starting the
worker processes, as a real sweep's does. Reported: runs per hour per pool size and the
speed-up over the first size (docs/design.md, "What the benchmarks must show": a sweep scales
with the cores it is given). With ``--process-per-job`` each size is measured a second time
with every job in a fresh process of its own, as on Dask
(:class:`~evofql.experiments.executor.ProcessPerJob`): the ratio is what that costs.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from evofql.experiments.executor import ProcessPerJob, make_executor, run_jobs
from evofql.experiments.jobs import Job, job_config


def register(subparsers) -> None:
    parser = subparsers.add_parser("sweep", help="runs per hour on 1 and 2 workers")
    parser.add_argument("--runs", type=int, default=4, help="runs in the batch (default 4)")
    parser.add_argument("--attempts", type=int, default=3, help="attempts per run (default 3)")
    parser.add_argument("--time-limit", type=float, default=30.0, metavar="SECONDS",
                        help="simulated seconds per attempt (default 30)")
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2],
                        help="pool sizes to compare (default: 1 2)")
    parser.add_argument("--process-per-job", action="store_true",
                        help="also measure each size with every job in a process of its own "
                             "(as on a Dask cluster)")
    parser.set_defaults(run=run)


def batch(out_dir: Path, runs: int, attempts: int, time_limit_s: float) -> list[Job]:
    """``runs`` independent jobs that differ only by seed."""
    return [Job(f"seed-{seed:02d}",
                job_config("tuned", "curve", "r1", True, seed, attempts, time_limit_s),
                str(Path(out_dir) / f"seed-{seed:02d}")) for seed in range(runs)]


def measure(workers: int, runs: int, attempts: int, time_limit_s: float, *,
            process_per_job: bool = False) -> float:
    """Wall seconds for the batch on a pool of ``workers`` (each job in a process of its own
    with ``process_per_job``); raises if a run failed."""
    with tempfile.TemporaryDirectory(prefix="evofql-sweep-") as tmp:
        jobs = batch(Path(tmp), runs, attempts, time_limit_s)
        start = time.perf_counter()
        with make_executor(workers) as (executor, slots):
            if process_per_job:
                executor = ProcessPerJob(executor)
            results = run_jobs(jobs, executor, slots)
        seconds = time.perf_counter() - start
    failed = [r for r in results if r.status != "done"]
    if failed:
        raise RuntimeError(f"{len(failed)} benchmark runs failed, e.g. {failed[0].error}")
    return seconds


def run(args) -> int:
    from rich.console import Console
    from rich.table import Table

    if args.runs < 1 or args.attempts < 1 or min(args.workers) < 1:
        raise ValueError("--runs, --attempts and --workers must be >= 1")
    rows = []
    for workers in args.workers:
        for own_process in (False, True) if args.process_per_job else (False,):
            seconds = measure(workers, args.runs, args.attempts, args.time_limit,
                              process_per_job=own_process)
            label = f"{workers}, a process per job" if own_process else str(workers)
            rows.append((label, seconds, args.runs * 3600 / seconds))
    table = Table(title=f"sweep: {args.runs} runs x {args.attempts} attempts "
                        f"(<= {args.time_limit:g} s each), tuned R1 evo, scenario 1")
    for column in ("workers", "wall s", "runs per hour", "speed-up"):
        table.add_column(column, justify="right")
    for workers, seconds, per_hour in rows:
        table.add_row(workers, f"{seconds:.1f}", f"{per_hour:.0f}",
                      f"{per_hour / rows[0][2]:.2f}x")
    Console().print(table)
    return 0

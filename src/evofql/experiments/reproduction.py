"""A whole reproduction: plan the jobs, run them with progress, write the tables.

Files in the output directory: ``plan.json`` (the :class:`PlanSettings`), ``runs/`` (one
training run per job, see :mod:`~evofql.experiments.jobs`), ``tables/tables.csv`` (every
cell and statistic, long format), ``tables/tables.md`` (the tables beside the paper's values
and the claims checked), and ``failures.txt`` (the jobs that failed, with their errors).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, replace
from pathlib import Path

from evofql.experiments.claims import Claim, check_claims
from evofql.experiments.csv_tables import tables_csv
from evofql.experiments.executor import JobResult, make_executor, run_jobs
from evofql.experiments.jobs import PlanSettings, plan_jobs
from evofql.experiments.markdown_tables import tables_markdown
from evofql.experiments.tables import Table, build_tables
from evofql.provenance import provenance
from evofql.training.files import write_atomic

PLAN_FILE = "plan.json"


@dataclass(frozen=True)
class Reproduction:
    """What :func:`reproduce` did and found."""

    results: list[JobResult]
    tables: list[Table]
    claims: list[Claim]


def save_plan(settings: PlanSettings, out_dir: Path) -> PlanSettings:
    """Write ``plan.json``; refuse a directory planned with other settings (the tables asked
    for may differ: the plan then covers the union)."""
    path = Path(out_dir) / PLAN_FILE
    if path.exists():
        saved = PlanSettings.from_dict(json.loads(path.read_text()))
        if replace(saved, tables=settings.tables) != settings:
            raise ValueError(f"{out_dir} holds a reproduction with other settings ({path}); "
                             "use the same flags or another --out")
        settings = replace(settings, tables=tuple(sorted(set(saved.tables) | set(settings.tables))))
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps({**settings.to_dict(), "provenance": provenance()},
                               indent=2) + "\n")
    return settings


def reproduce(settings: PlanSettings, out_dir: Path, *, workers: int = 2,
              scheduler: str | None = None, on_change=None) -> Reproduction:
    """Run every job of ``settings`` that is not finished, then build and write the tables.

    Parameters
    ----------
    settings : PlanSettings
    out_dir : Path
    workers : int
        Local process-pool size (one single-threaded job per core).
    scheduler : str, optional
        ``tcp://HOST:PORT`` of a Dask scheduler instead of the local pool.
    on_change : callable, optional
        ``on_change(counts, result)``, see :func:`~evofql.experiments.executor.run_jobs`.
    """
    out_dir = Path(out_dir)
    save_plan(settings, out_dir)
    jobs = plan_jobs(settings, out_dir)
    with make_executor(workers, scheduler) as (executor, slots):
        results = run_jobs(jobs, executor, slots, on_change=on_change)
    failures = [r for r in results if r.status == "failed"]
    failure_file = out_dir / "failures.txt"
    if failures:
        write_atomic(failure_file, "".join(f"{r.job.key}: {r.error}\n" for r in failures))
    else:
        failure_file.unlink(missing_ok=True)
    built = build_tables(settings, jobs)
    claims = check_claims(built)
    table_dir = out_dir / "tables"
    table_dir.mkdir(exist_ok=True)
    write_atomic(table_dir / "tables.csv", tables_csv(built))
    write_atomic(table_dir / "tables.md", tables_markdown(built, claims))
    return Reproduction(results, built, claims)

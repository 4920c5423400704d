"""A whole reproduction, run and tabulated: :func:`reproduce` runs its jobs
(:func:`evofql.experiments.reproduction.run_reproduction`), builds Tables III–V and tests the
claims (:mod:`evofql.analysis`), and writes ``tables/tables.csv`` (every cell and statistic,
long format) and ``tables/tables.md`` (the tables beside the paper's values and the claims
tested).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from evofql.analysis.claims import Claim, check_claims
from evofql.analysis.tables import Table, build_tables, has_trajectories
from evofql.experiments.executor import JobResult
from evofql.experiments.jobs import PlanSettings, is_finished
from evofql.experiments.reproduction import run_reproduction
from evofql.report.csv_tables import tables_csv
from evofql.report.markdown_tables import tables_markdown
from evofql.training.files import write_atomic


@dataclass(frozen=True)
class Reproduction:
    """What :func:`reproduce` did and found."""

    results: list[JobResult]
    tables: list[Table]
    claims: list[Claim]


def reproduce(settings: PlanSettings, out_dir: Path, *, workers: int = 2,
              scheduler: str | None = None, on_change=None) -> Reproduction:
    """Run every job of ``settings`` that is not finished, then build and write the tables
    (parameters: :func:`~evofql.experiments.reproduction.run_reproduction`'s)."""
    out_dir = Path(out_dir)
    jobs, results = run_reproduction(settings, out_dir, workers=workers, scheduler=scheduler,
                                     on_change=on_change)
    built = build_tables(settings, jobs, distinct=all(
        has_trajectories(job) for job in jobs if is_finished(job)))
    claims = check_claims(built)
    table_dir = out_dir / "tables"
    table_dir.mkdir(exist_ok=True)
    write_atomic(table_dir / "tables.csv", tables_csv(built))
    write_atomic(table_dir / "tables.md", tables_markdown(built, claims))
    return Reproduction(results, built, claims)

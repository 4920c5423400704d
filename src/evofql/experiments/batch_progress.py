"""Progress of a batch of jobs: runs done, running, left and failed, and the time left."""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator
from typing import Any

from rich.console import Console
from rich.markup import escape
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from evofql.experiments.executor import JobCounts, JobResult


def duration_text(seconds: float | None) -> str:
    """``h:mm:ss``, or "estimating" for None."""
    if seconds is None:
        return "estimating"
    minutes, secs = divmod(round(seconds), 60)
    hours, minutes = divmod(minutes, 60)
    return f"{hours}:{minutes:02d}:{secs:02d}"


@contextlib.contextmanager
def job_progress(console: Console, *, disable: bool = False, what: str = "runs",
                 key: Callable[[Any], str] = lambda result: result.job.key,
                 ) -> Iterator[Callable[[JobCounts, Any], None]]:
    """Yield the ``on_change`` callback of :func:`~evofql.experiments.executor.run_jobs`
    (``what``: what the bar counts; ``key``: a result's name, e.g. a benchmark cell's for
    :func:`~evofql.experiments.benchmark_run.run_cells`); each failure is printed as it
    happens, with its error."""
    progress = Progress(TextColumn(what), BarColumn(), MofNCompleteColumn(),
                        TextColumn("{task.fields[status]}"), TimeElapsedColumn(),
                        console=console, disable=disable)
    task = progress.add_task(what, total=None, status="")

    def on_change(counts: JobCounts, result: JobResult | None) -> None:
        finished = counts.skipped + counts.done + counts.failed
        progress.update(task, total=counts.total, completed=finished, status=(
            f"done {counts.done}, skipped {counts.skipped}, running {counts.running}, "
            f"left {counts.left}, failed {counts.failed}, "
            f"time left ≈ {duration_text(counts.eta_s())}"))
        if result is not None and result.status == "failed":
            progress.console.print(f"[red]failed[/] {escape(key(result))}: "
                                   f"{escape(str(result.error))}", highlight=False)

    with progress:
        yield on_change

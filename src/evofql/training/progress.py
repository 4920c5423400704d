"""A progress bar for training runs: attempts done, last outcome, best distance so far."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator, Sequence
from typing import Any

from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from evofql.rollout import AttemptResult, Callback


class AttemptProgress(Callback):
    """Advances a Rich progress bar by one at the end of each attempt."""

    def __init__(self, progress: Progress, task: Any, done_rows: Sequence[dict[str, Any]]):
        self.progress, self.task = progress, task
        self.best = min((float(r["min_target_distance_m"]) for r in done_rows),
                        default=float("inf"))
        self.successes = sum(r["outcome"] == "success" for r in done_rows)

    def on_attempt_end(self, result: AttemptResult) -> None:
        self.best = min(self.best, result.min_target_distance_m)
        self.successes += result.success
        self.progress.update(self.task, advance=1, status=(
            f"last: {result.outcome:9s} best {self.best:.2f} m  successes {self.successes}"))


@contextlib.contextmanager
def attempt_progress(label: str, total: int, done_rows: Sequence[dict[str, Any]], *,
                     disable: bool = False) -> Iterator[AttemptProgress]:
    """Yield the rollout callback that shows the run's progress while the context is open."""
    progress = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                        TextColumn("{task.fields[status]}"), TimeElapsedColumn(),
                        disable=disable)
    task = progress.add_task(label, total=total, completed=len(done_rows), status="")
    with progress:
        yield AttemptProgress(progress, task, done_rows)

"""A progress line for training runs: the attempt, the last outcome, the best distance so far
and the successes, readable in 80 columns.

The run's label goes on a line of its own above, so that the progress line itself stays
short: ``attempt 123/500 ━━━━━━━━ last collision, best 1.23 m, 12 successes 0:12:34``
(74 columns; up to 999 attempts and 99 successes it fits 80).
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator, Sequence
from typing import Any

from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

from evofql.environment.rollout import AttemptResult, Callback

BAR_WIDTH = 8
"""Columns of the bar: the numbers beside it say more."""


def status_text(outcome: str | None, best_m: float, num_successes: int) -> str:
    """The part of the line after the bar (``outcome`` None before the first attempt ends)."""
    if outcome is None:
        return "first attempt under way"
    best = f"{best_m:.2f} m" if best_m != float("inf") else "none"
    plural = "" if num_successes == 1 else "es"
    return f"last {outcome}, best {best}, {num_successes} success{plural}"


class AttemptProgress(Callback):
    """Advances a Rich progress line by one at the end of each attempt."""

    def __init__(self, progress: Progress, task: Any, done_rows: Sequence[dict[str, Any]]):
        self.progress, self.task = progress, task
        self.best = min((float(r["min_target_distance_m"]) for r in done_rows),
                        default=float("inf"))
        self.successes = sum(r["outcome"] == "success" for r in done_rows)
        last = done_rows[-1]["outcome"] if done_rows else None
        progress.update(task, status=status_text(last, self.best, self.successes))

    def on_attempt_end(self, result: AttemptResult) -> None:
        self.best = min(self.best, result.min_target_distance_m)
        self.successes += result.success
        self.progress.update(self.task, advance=1, status=status_text(
            result.outcome, self.best, self.successes))


@contextlib.contextmanager
def attempt_progress(label: str, total: int, done_rows: Sequence[dict[str, Any]], *,
                     disable: bool = False, console: Console | None = None
                     ) -> Iterator[AttemptProgress]:
    """Yield the rollout callback that shows the run's progress while the context is open.

    Parameters
    ----------
    label : str
        The run (scenario, reward, variant, seed), printed once above the line.
    total : int
        Attempts in the run.
    done_rows : sequence of dict
        Rows of the attempts already done (a resumed run).
    disable : bool
        Show nothing.
    console : rich.console.Console, optional
        Where to draw (default: the terminal).
    """
    progress = Progress(TextColumn("attempt {task.completed:.0f}/{task.total:.0f}"),
                        BarColumn(bar_width=BAR_WIDTH), TextColumn("{task.fields[status]}"),
                        TimeElapsedColumn(), disable=disable, console=console)
    task = progress.add_task(label, total=total, completed=len(done_rows), status="")
    callback = AttemptProgress(progress, task, done_rows)
    if not disable:
        progress.console.print(label)
    with progress:
        yield callback

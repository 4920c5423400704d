"""A progress bar for training runs: attempts done, last outcome, best distance so far."""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator
from typing import Any

from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn


@contextlib.contextmanager
def attempt_progress(label: str, total: int, done_rows: list[dict[str, Any]], *,
                     disable: bool = False) -> Iterator[Callable[[dict[str, Any]], None]]:
    """Yield the callback that advances the bar by one finished attempt."""
    best = min((r["min_target_distance_m"] for r in done_rows), default=float("inf"))
    successes = sum(r["outcome"] == "success" for r in done_rows)
    progress = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                        TextColumn("{task.fields[status]}"), TimeElapsedColumn(),
                        disable=disable)
    task = progress.add_task(label, total=total, completed=len(done_rows), status="")

    def on_attempt(row: dict[str, Any]) -> None:
        nonlocal best, successes
        best = min(best, row["min_target_distance_m"])
        successes += row["outcome"] == "success"
        progress.update(task, advance=1, status=(
            f"last: {row['outcome']:9s} best {best:.2f} m  successes {successes}"))

    with progress:
        yield on_attempt

"""Timing helpers shared by the benchmarks: medians and spreads, printed as Rich tables."""

from __future__ import annotations

import numpy as np
from rich.console import Console
from rich.table import Table


def summary_ms(seconds: np.ndarray) -> tuple[float, float, float]:
    """Median, 10th and 90th percentile in milliseconds."""
    p10, median, p90 = np.percentile(seconds * 1e3, [10, 50, 90])
    return float(median), float(p10), float(p90)


def print_parts(title: str, parts: dict[str, np.ndarray], console: Console) -> None:
    """A table of the median and 10–90 % spread of each part's seconds per step."""
    table = Table(title=title)
    for column in ("part", "median ms", "p10 ms", "p90 ms"):
        table.add_column(column, justify="left" if column == "part" else "right")
    for name, seconds in parts.items():
        median, p10, p90 = summary_ms(seconds)
        table.add_row(name, f"{median:.3f}", f"{p10:.3f}", f"{p90:.3f}")
    console.print(table)

"""Tables III–V as one long CSV (``DIR/tables/tables.csv`` of a reproduction): one line per
table, preset, row, column and statistic, with the numbers apart and the cell's text."""

from __future__ import annotations

import csv
import io
from collections.abc import Sequence

from evofql.analysis.statistics import AttemptsCell
from evofql.analysis.tables import Table

CSV_FIELDS = ("table", "preset", "model", "column", "metric", "seeds", "succeeded", "share",
              "budget", "median", "ci_low", "ci_high", "ours", "paper")
"""Columns; ``model`` and ``column`` are the rows' and columns' labels. Attempts to the first
success (Tables III, V): the Kaplan–Meier median and its 95 % interval, empty where not
reached within ``budget`` (or no run finished). Solutions (Table IV): the median over the
seeds and its bootstrap interval; ``budget`` empty."""


def _numbers(stats) -> dict[str, str]:
    if isinstance(stats, AttemptsCell):
        km = stats.km
        values = (None, None, None) if km is None else (km.median, *km.median_interval)
        budget = str(stats.budget)
    else:
        interval = stats.interval or (None, None)
        values, budget = (stats.median, *interval), ""
    shown = ["" if v is None else f"{v:g}" for v in values]
    return {"budget": budget, "median": shown[0], "ci_low": shown[1], "ci_high": shown[2]}


def tables_csv(tables: Sequence[Table]) -> str:
    """All tables in one long CSV: one line per cell and statistic."""
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=CSV_FIELDS, lineterminator="\n")
    writer.writeheader()
    for table in tables:
        for row in table.rows:
            for column in table.columns:
                for metric, stats in zip(table.metrics, table.cells[(row, column)], strict=True):
                    share = stats.succeeded / stats.seeds if stats.seeds else None
                    writer.writerow({
                        "table": table.number, "preset": table.preset, "model": row.label,
                        "column": column.label, "metric": metric, "seeds": stats.seeds,
                        "succeeded": stats.succeeded,
                        "share": "" if share is None else f"{share:.3f}",
                        **_numbers(stats), "ours": stats.text(),
                        "paper": table.paper(row, column)})
    return buffer.getvalue()

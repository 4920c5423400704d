"""Tables III–V as one long CSV (``DIR/tables/tables.csv`` of a reproduction): one line per
table, preset, row, column and statistic, with the numbers apart and the cell's text."""

from __future__ import annotations

import csv
import io
from collections.abc import Sequence

from evofql.experiments.tables import Table

CSV_FIELDS = ("table", "preset", "model", "column", "metric", "seeds", "succeeded", "share",
              "median", "ci_low", "ci_high", "ours", "paper")
"""Columns; ``model`` and ``column`` are the rows' and columns' labels; ``share``,
``median`` and the interval are empty where no seed finished or none succeeded."""


def tables_csv(tables: Sequence[Table]) -> str:
    """All tables in one long CSV: one line per cell and statistic."""
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=CSV_FIELDS, lineterminator="\n")
    writer.writeheader()
    for table in tables:
        for row in table.rows:
            for column in table.columns:
                for metric, stats in zip(table.metrics, table.cells[(row, column)], strict=True):
                    interval = stats.interval if stats.succeeded else None
                    writer.writerow({
                        "table": table.number, "preset": table.preset, "model": row.label,
                        "column": column.label, "metric": metric, "seeds": stats.seeds,
                        "succeeded": stats.succeeded,
                        "share": "" if stats.share is None else f"{stats.share:.3f}",
                        "median": "" if interval is None else f"{stats.median:g}",
                        "ci_low": "" if interval is None else f"{interval[0]:g}",
                        "ci_high": "" if interval is None else f"{interval[1]:g}",
                        "ours": stats.text(), "paper": table.paper(row, column)})
    return buffer.getvalue()

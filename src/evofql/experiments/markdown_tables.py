"""Tables III–V and the claims as Markdown (``DIR/tables/tables.md`` of a reproduction)."""

from __future__ import annotations

from collections.abc import Sequence

from evofql.experiments.claims import Claim
from evofql.experiments.tables import CELL_LEGEND, Table


def table_markdown(table: Table) -> str:
    """One table: a row per model, our cell and the paper's side by side per column."""
    header = ["Model"] + [f"{c.label} {side}" for c in table.columns
                          for side in ("ours", "paper")]
    lines = [f"### {table.title}", "", "| " + " | ".join(header) + " |",
             "|" + "---|" * len(header)]
    for row in table.rows:
        cells = [text for c in table.columns for text in (table.ours(row, c),
                                                          table.paper(row, c))]
        lines.append(f"| {row.label} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def tables_markdown(tables: Sequence[Table], claims: Sequence[Claim]) -> str:
    """The whole document: the legend, every table, then the claims checked."""
    parts = ["# Tables III–V reproduced", "", CELL_LEGEND, ""]
    parts += [table_markdown(t) for t in tables]
    if claims:
        parts += ["## The paper's claims against ours", ""]
        parts += [f"- **{c.preset}**: {c.claim}: **{c.verdict}** ({c.detail})" for c in claims]
    return "\n".join(parts) + "\n"

"""What the paper's own perception changes: the fidelity rows of Tables III–IV (preset
``paper``'s R1 models with the classic single-scale Horn–Schunck flow on the full 256² frame
that the paper ran, Section III-A; :attr:`~evofql.experiments.jobs.PlanSettings.fidelity`)
against the same preset's R1 rows with its own perception, on the same seeds, so that a
reader sees what the paper's own perception gives.

Not one of the paper's claims: a measurement of how much the perception the package uses
instead matters to learning. Table III: per scenario and evolution variant, the attempts to
the first success, classic against the preset's own flow, by the log-rank test (runs without
a success censored at the budget; hazard ratio > 1: classic succeeds sooner); Table IV: the
successes per run, by the Mann–Whitney U test (rank-biserial r > 0: classic has more). Each
table's comparisons are Holm-adjusted together at
:data:`~evofql.analysis.claims.SIGNIFICANCE`, as a claim's are.
"""

from __future__ import annotations

from evofql.analysis.cells import ModelRow
from evofql.analysis.claims import (
    Comparison,
    count_comparison,
    holm_with_power,
    survival_comparison,
)
from evofql.analysis.tables import Table
from evofql.experiments.jobs import PAPER_FLOW_METHOD


def fidelity_comparisons(table: Table) -> list[Comparison]:
    """Each fidelity row of ``table`` (Table III or IV) against the preset's row of the same
    model, per column, Holm-adjusted together; none where the table has no fidelity row."""
    found = []
    for row in table.rows:
        if row.flow_method != PAPER_FLOW_METHOD:
            continue
        own = ModelRow(row.reward, row.evolution)
        for column in table.columns:
            label = (f"{column.label}, {own.label}: {PAPER_FLOW_METHOD} HS against the "
                     "preset's flow")
            classic, mine = table.cells[(row, column)][0], table.cells[(own, column)][0]
            found.append(survival_comparison(label, classic, mine, True) if table.number == 3
                         else count_comparison(label, classic, mine))
    return holm_with_power(found)

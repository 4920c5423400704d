"""What the paper's own perception changes: the fidelity rows of Tables III–IV (preset
``paper``'s R1 models with the classic single-scale Horn–Schunck flow on the full 256² frame
that the paper ran, Section III-A; :attr:`~evofql.experiments.jobs.PlanSettings.fidelity`)
against the same preset's R1 rows with its own perception, on the same seeds (issue 12, item
1: "so a reader sees what the paper's own perception gives").

Not one of the paper's claims: a measurement of how much the perception the package uses
instead matters to learning. Table III: per scenario and evolution variant, the attempts to
the first success, classic against the preset's own flow, by the log-rank test (runs without
a success censored at the budget; hazard ratio > 1: classic succeeds sooner); Table IV: the
successes per run, by the Mann–Whitney U test (rank-biserial r > 0: classic has more). Each
table's comparisons are Holm-adjusted together at
:data:`~evofql.experiments.claims.SIGNIFICANCE`, as a claim's are.
"""

from __future__ import annotations

from collections.abc import Sequence

from evofql.experiments.cells import ModelRow
from evofql.experiments.claims import LOGRANK, MANN_WHITNEY, SIGNIFICANCE, Comparison, with_power
from evofql.experiments.jobs import PAPER_FLOW_METHOD
from evofql.experiments.statistics import holm_adjusted, logrank_test, mann_whitney_test
from evofql.experiments.tables import Table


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
            found.append(_compare(table.number, label, table.cells[(row, column)][0],
                                  table.cells[(own, column)][0]))
    tested = [c for c in found if c.result is not None]
    level = SIGNIFICANCE / max(len(tested), 1)
    adjusted = iter(holm_adjusted([c.result.p_value for c in tested]))
    return [c if c.result is None else with_power(c, next(adjusted), level) for c in found]


def _compare(number: int, label: str, classic, own) -> Comparison:
    if not classic.seeds or not own.seeds:
        return Comparison(label, LOGRANK if number == 3 else MANN_WHITNEY, None, None)
    if number == 3:
        return Comparison(label, LOGRANK, logrank_test(
            classic.first_successes, classic.budget, own.first_successes, own.budget), None)
    return Comparison(label, MANN_WHITNEY, mann_whitney_test(classic.values, own.values), None)


def fidelity_markdown(tables: Sequence[Table], *, heading: str = "###") -> list[str]:
    """The section of :func:`fidelity_comparisons` for every table with fidelity rows (Tables
    III and IV of preset ``paper``); empty where there are none."""
    from evofql.experiments.markdown_tables import comparisons_markdown

    parts = []
    for table in tables:
        if table.number not in (3, 4):
            continue
        comparisons = fidelity_comparisons(table)
        if not comparisons:
            continue
        significant = sum(c.significant for c in comparisons)
        tested = sum(c.result is not None for c in comparisons)
        parts += [f"{heading}# {table.title}: {PAPER_FLOW_METHOD} HS against the preset's "
                  "flow", "", f"{significant} of {tested} comparisons significant at "
                  f"α = {SIGNIFICANCE:g}, Holm-adjusted.", "",
                  *comparisons_markdown(comparisons), ""]
    if not parts:
        return []
    return [f"{heading} The paper's perception against the preset's (fidelity rows)", "",
            "Not a claim of the paper: how much the flow the package uses instead of the "
            "paper's single-scale Horn–Schunck matters to learning "
            "(`evofql.experiments.fidelity`); a fidelity row's seeds are the first of the "
            "preset's row (all of them once the row is complete). HR > 1 or r > 0: the "
            "paper's perception does better.", "", *parts]

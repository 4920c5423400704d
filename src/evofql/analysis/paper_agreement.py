"""The paper's numbers against ours, cell by cell: which of the values its text gives for
Tables III and V the reproduction (preset ``paper``) reproduces, and, where it does not,
whether the paper's own perception (classic HS) does: the same cell of a reproduction of
preset ``paper-classic`` (``paper`` with the classic flow) where one is given, else the
fidelity row of the same model in the same table (R1 of Table III).

The rule: a number of attempts reproduces when it lies within our cell's 95 % interval of
the Kaplan–Meier median (an interval open above where the median is not reached within the
budget); the paper's "N/A" (no run of the paper succeeded) reproduces when none of our runs
succeeded either. The paper gives one number a cell and does not say over how many runs.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

from evofql.analysis.cells import Column, ModelRow
from evofql.analysis.paper_values import NOT_GIVEN, NOT_IN_PAPER, NOT_IN_TABLE_V
from evofql.analysis.statistics import AttemptsCell
from evofql.analysis.tables import Table
from evofql.experiments.jobs import PAPER_FLOW_METHOD

PRESET = "paper"
"""The preset whose cells are the reproduction of the paper's."""
CLASSIC_PRESET = "paper-classic"
"""The preset that is :data:`PRESET` with the paper's own perception, classic HS."""
NO_SUCCESS = "N/A"
"""The paper's notation for a cell where no run succeeded."""

Reason = Literal["agrees", "flow", "not the flow alone", "no classic row"]
"""Why a cell may differ: ``agrees`` (it does not); ``flow`` (with the paper's classic HS
it agrees); ``not the flow alone`` (with classic HS it does not agree either);
``no classic row`` (no finished run of the cell with the paper's flow: the fidelity rows are
R1's of Tables III–IV, and a ``paper-classic`` reproduction may be missing or unfinished)."""


@dataclass(frozen=True)
class CellAgreement:
    """One cell the paper gives a value of."""

    table: int
    row: ModelRow
    column: Column
    paper: str
    ours: AttemptsCell
    classic: AttemptsCell | None
    """The cell with the paper's classic HS (module docstring), None without a finished run."""
    reproduced: bool
    classic_reproduced: bool | None
    reason: Reason


def reproduces(paper: str, cell: AttemptsCell) -> bool:
    """Whether ``cell`` reproduces the paper's value (module docstring); a cell without
    finished runs reproduces nothing."""
    if not cell.seeds:
        return False
    if paper == NO_SUCCESS:
        return cell.succeeded == 0
    value = float(paper)
    low, high = cell.km.median_interval  # None: '> B', beyond the budget
    above_low = value > cell.budget if low is None else value >= low
    return above_low and (high is None or value <= high)


def paper_agreements(tables: Sequence[Table],
                     classic_tables: Sequence[Table] = ()) -> list[CellAgreement]:
    """Every cell of Tables III and V of preset :data:`PRESET` with a value in the paper, in
    table, row and column order; ``classic_tables``: the tables of a reproduction of
    :data:`CLASSIC_PRESET` of the same design (the same scenarios, seeds and budgets)."""
    found = []
    classic_cells = {(table.number, row, column): cells[0]
                     for table in classic_tables if table.preset == CLASSIC_PRESET
                     for (row, column), cells in table.cells.items() if cells[0].seeds}
    for table in tables:
        if table.preset != PRESET or table.number not in (3, 5):
            continue
        for row in table.rows:
            if row.flow_method is not None or row.scratch_baseline:
                continue
            fidelity_row = dataclasses.replace(row, flow_method=PAPER_FLOW_METHOD)
            for column in table.columns:
                paper = table.paper(row, column)
                if paper in (NOT_GIVEN, NOT_IN_PAPER, NOT_IN_TABLE_V):
                    continue
                ours = table.cells[(row, column)][0]
                classic = classic_cells.get((table.number, row, column))
                if classic is None and (fidelity_row, column) in table.cells:
                    fidelity = table.cells[(fidelity_row, column)][0]
                    classic = fidelity if fidelity.seeds else None
                reproduced = reproduces(paper, ours)
                classic_reproduced = None if classic is None else reproduces(paper, classic)
                reason: Reason = ("agrees" if reproduced else "no classic row"
                                  if classic is None else "flow" if classic_reproduced
                                  else "not the flow alone")
                found.append(CellAgreement(table.number, row, column, paper, ours, classic,
                                           reproduced, classic_reproduced, reason))
    return found

"""The paper's Tables III–V (Section IV) as its text gives them, keyed by typed cells.

The extracted tables lack some cells (Table III's whole Scenario 1 column and R1 non evo on
scenario 2; all of Table IV; R1 non evo 1 → 2 in Table V): those are :data:`NOT_GIVEN`, never
guessed. The text says that only R0 evo came within 10 % in scenario 3, that the evolutionary
models found more solutions, and that transfer took more attempts on scenario 2 and none
reached scenario 3. "N/A" is the paper's own notation for a cell where no run succeeded.
Beside a fidelity row (R1 with the paper's own perception) stands the paper's value of the
same reward and evolution: it is the paper's own run of that model. A scenario file's column
(:mod:`~evofql.experiments.scenario_files`) has no paper value at all: :data:`NOT_IN_PAPER`.
"""

from __future__ import annotations

import dataclasses

from evofql.analysis.cells import Column, ModelRow, ScenarioColumn, TransferColumn

NOT_GIVEN = "not given"
"""A cell the paper's text does not give (missing from the extracted tables)."""
NOT_IN_PAPER = "not in the paper"
"""The paper's value in the column of a scenario file: a layout the paper never ran."""
NOT_IN_TABLE_V = "(not in Table V)"
"""The paper's value beside our from-scratch baseline rows of Table V."""

_R0, _R0_EVO = ModelRow("r0", False), ModelRow("r0", True)
_R1, _R1_EVO = ModelRow("r1", False), ModelRow("r1", True)
_S1, _S2, _S3 = ScenarioColumn("curve"), ScenarioColumn("s-curve"), ScenarioColumn("maze")
_S1_TO_2, _S2_TO_3 = TransferColumn("curve", "s-curve"), TransferColumn("s-curve", "maze")

PAPER_VALUES: dict[int, dict[tuple[ModelRow, Column], str]] = {
    3: {(_R0, _S1): NOT_GIVEN, (_R0, _S2): "14", (_R0, _S3): "N/A",
        (_R1, _S1): NOT_GIVEN, (_R1, _S2): NOT_GIVEN, (_R1, _S3): "N/A",
        (_R0_EVO, _S1): NOT_GIVEN, (_R0_EVO, _S2): "28", (_R0_EVO, _S3): "15",
        (_R1_EVO, _S1): NOT_GIVEN, (_R1_EVO, _S2): "12", (_R1_EVO, _S3): "N/A"},
    4: {},
    5: {(_R1, _S1_TO_2): NOT_GIVEN, (_R1, _S2_TO_3): "N/A",
        (_R1_EVO, _S1_TO_2): "46", (_R1_EVO, _S2_TO_3): "N/A"},
}
"""Table number → (row, column) → the paper's value, as its text writes it."""


def paper_value(number: int, row: ModelRow, column: Column) -> str:
    """The paper's value of one cell of Table ``number``: :data:`NOT_GIVEN` where its text
    lacks it, :data:`NOT_IN_PAPER` in a scenario file's column, :data:`NOT_IN_TABLE_V` for
    our from-scratch baseline rows; a fidelity row gets its model's."""
    if isinstance(column, ScenarioColumn) and not column.in_paper:
        return NOT_IN_PAPER
    if row.scratch_baseline:
        return NOT_IN_TABLE_V
    model = dataclasses.replace(row, flow_method=None)
    return PAPER_VALUES[number].get((model, column), NOT_GIVEN)

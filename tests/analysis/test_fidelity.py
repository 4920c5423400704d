"""The fidelity rows against the preset's own rows (evofql.analysis.fidelity): the tests
worked by hand, Holm over each table's comparisons, nothing for tables without such rows."""

import math

import pytest
from scipy import stats

from evofql.analysis.cells import ModelRow, ScenarioColumn
from evofql.analysis.fidelity import fidelity_comparisons
from evofql.analysis.statistics import AttemptsCell, CellStats
from evofql.analysis.tables import Table
from evofql.report.markdown_tables import fidelity_markdown

CURVE, S_CURVE = ScenarioColumn("curve"), ScenarioColumn("s-curve")
R0 = ModelRow("r0", True)
OWN = ModelRow("r1", True)
CLASSIC = ModelRow("r1", True, flow_method="classic")


def _table(number, cells, rows=(R0, OWN, CLASSIC)):
    return Table(number, "paper", rows, (CURVE, S_CURVE), cells, distinct=False)


def test_table_iii_compares_first_successes_by_log_rank_with_holm_over_the_table():
    # curve: the hand-worked example of test_comparisons (classic [1, 2], own [3, none]);
    # s-curve: the same runs both ways, nothing to tell apart.
    cells = {(R0, c): (AttemptsCell((None,), 3),) for c in (CURVE, S_CURVE)}
    cells |= {(CLASSIC, CURVE): (AttemptsCell((1, 2), 3),),
              (OWN, CURVE): (AttemptsCell((3, None), 3),),
              (CLASSIC, S_CURVE): (AttemptsCell((2, 2), 3),),
              (OWN, S_CURVE): (AttemptsCell((2, 2), 3),)}
    curve, s_curve = fidelity_comparisons(_table(3, cells))
    p = 2 * stats.norm.sf(7 / math.sqrt(17))
    assert curve.label == ("Scenario 1 (curve), R1 evo: classic HS against the preset's "
                           "flow")
    assert curve.result.p_value == pytest.approx(p)
    assert curve.result.hazard_ratio == pytest.approx(math.exp((7 / 6) / (17 / 36)))
    assert s_curve.result.p_value == 1.0
    assert curve.adjusted_p == pytest.approx(min(1.0, 2 * p))  # Holm: the smaller p × 2
    assert s_curve.adjusted_p == 1.0


def test_table_iv_compares_the_solutions_by_mann_whitney():
    cells = {(R0, c): (CellStats((0.0,), 1, 0),) for c in (CURVE, S_CURVE)}
    cells |= {(CLASSIC, c): (CellStats((3.0, 4.0), 2, 2),) for c in (CURVE, S_CURVE)}
    cells |= {(OWN, c): (CellStats((0.0, 1.0), 2, 1),) for c in (CURVE, S_CURVE)}
    comparisons = fidelity_comparisons(_table(4, cells))
    assert [c.result.rank_biserial for c in comparisons] == [1.0, 1.0]  # classic has more
    lines = "\n".join(fidelity_markdown([_table(4, cells)]))
    assert "### The paper's perception against the preset's (fidelity rows)" in lines
    assert "0 of 2 comparisons significant" in lines  # 2 runs a cell cannot reach α


def test_a_table_without_fidelity_rows_has_no_comparisons():
    rows = (R0, OWN)
    cells = {(row, c): (AttemptsCell((1,), 3),) for row in rows for c in (CURVE, S_CURVE)}
    assert fidelity_comparisons(_table(3, cells, rows)) == []
    assert fidelity_markdown([_table(3, cells, rows)]) == []


def test_a_reproductions_tables_md_ends_with_the_fidelity_comparisons():
    from evofql.report.markdown_tables import tables_markdown
    cells = {(row, c): (AttemptsCell((1, None), 3),) for row in (R0, OWN, CLASSIC)
             for c in (CURVE, S_CURVE)}
    markdown = tables_markdown([_table(3, cells)], [])
    head, tail = markdown.split("## The paper's perception against the preset's (fidelity rows)")
    assert "### Table III" in head
    assert "### Table III: attempts to reach a solution, preset 'paper': classic HS" in tail

import csv
import io

import pytest

from evofql.experiments.cells import ModelRow, ScenarioColumn, TransferColumn
from evofql.experiments.claims import check_claims
from evofql.experiments.csv_tables import tables_csv
from evofql.experiments.jobs import PlanSettings, plan_jobs
from evofql.experiments.markdown_tables import table_markdown
from evofql.experiments.paper_values import NOT_GIVEN, NOT_IN_TABLE_V, PAPER_VALUES
from evofql.experiments.statistics import CellStats, bootstrap_median_interval, first_success
from evofql.experiments.tables import Table, build_tables

S1 = ScenarioColumn("curve")
R0, R1, R0_EVO, R1_EVO = (ModelRow("r0", False), ModelRow("r1", False), ModelRow("r0", True),
                          ModelRow("r1", True))


def test_bootstrap_interval_brackets_the_median_and_is_reproducible():
    values = [3, 5, 8, 9, 12, 20]
    low, high = bootstrap_median_interval(values)
    assert low <= 8.5 <= high and low >= 3 and high <= 20
    assert bootstrap_median_interval(values) == (low, high)
    assert bootstrap_median_interval([7, 7, 7]) == (7.0, 7.0)


def test_first_success_within_budget():
    rows = [{"attempt": str(i), "outcome": o}
            for i, o in enumerate(["collision", "timeout", "success", "success"], start=1)]
    assert first_success(rows, 4) == 3
    assert first_success(rows, 2) is None


def test_cell_text_gives_na_when_no_seed_succeeded():
    assert CellStats((), 5, 0).text() == "N/A 0/5"
    assert CellStats((), 0, 0).text() == "no runs"
    assert CellStats((12.0, 14.0, 16.0), 5, 3).text().endswith("3/5")
    assert CellStats((12.0, 14.0, 16.0), 5, 3).text().startswith("14 [")
    assert CellStats((1.0, 2.0), 2, 2).text().startswith("1.5 [")


def test_typed_cells_are_labelled_as_the_paper_names_them():
    assert ScenarioColumn("maze").label == "Scenario 3 (maze)"
    assert TransferColumn("s-curve", "maze").label == "Scenario 2 to 3"
    assert [r.label for r in (R0, R1_EVO)] == ["R0 non evo", "R1 evo"]
    assert ModelRow("r1", True, scratch_baseline=True).label == "R1 evo, from scratch (ours)"
    with pytest.raises(ValueError, match="unknown scenario 'corridor'"):
        _ = ScenarioColumn("corridor").label


def test_every_paper_value_lands_in_a_cell_of_the_full_tables(tmp_path):
    settings = PlanSettings(presets=("tuned",))
    tables = build_tables(settings, plan_jobs(settings, tmp_path))  # no run finished
    shown = {(t.number, r.label, c.label): t.paper(r, c)
             for t in tables for r in t.rows for c in t.columns}
    given = {k: v for k, v in shown.items() if v not in (NOT_GIVEN, NOT_IN_TABLE_V)}
    assert given == {(3, "R0 non evo", "Scenario 2 (s-curve)"): "14",
                     (3, "R0 non evo", "Scenario 3 (maze)"): "N/A",
                     (3, "R1 non evo", "Scenario 3 (maze)"): "N/A",
                     (3, "R0 evo", "Scenario 2 (s-curve)"): "28",
                     (3, "R0 evo", "Scenario 3 (maze)"): "15",
                     (3, "R1 evo", "Scenario 2 (s-curve)"): "12",
                     (3, "R1 evo", "Scenario 3 (maze)"): "N/A",
                     (5, "R1 non evo", "Scenario 2 to 3"): "N/A",
                     (5, "R1 evo", "Scenario 1 to 2"): "46",
                     (5, "R1 evo", "Scenario 2 to 3"): "N/A"}
    for number, values in PAPER_VALUES.items():  # no key the tables do not have
        table = next(t for t in tables if t.number == number)
        assert set(values) <= set(table.cells)
    assert {t.ours(r, c) for t in tables for r in t.rows for c in t.columns} == {
        "no runs", "no runs; distinct no runs"}


def _table(number, cells, columns=(S1,)):
    return Table(number, "tuned", tuple(cells), tuple(columns),
                 {(r, c): s for r, s in cells.items() for c in columns})


def test_claims_are_checked_both_ways():
    fast, slow, never = CellStats((5.0,), 2, 1), CellStats((20.0,), 2, 1), CellStats((), 2, 0)
    table3 = _table(3, {R0: (slow,), R1: (fast,), R0_EVO: (fast,), R1_EVO: (never,)})
    claim = check_claims([table3])[0]
    assert claim.verdict == "mixed" and "1 agree, 1 disagree" in claim.detail
    many, few = CellStats((4.0, 6.0), 2, 2), CellStats((0.0, 1.0), 2, 1)
    table4 = _table(4, {R0: (few, few), R1: (few, few), R0_EVO: (many, many),
                        R1_EVO: (many, many)})
    assert check_claims([table4])[0].verdict == "agrees"
    scratch = ModelRow("r1", False, scratch_baseline=True)
    scratch_evo = ModelRow("r1", True, scratch_baseline=True)
    table5 = _table(5, {R1: (fast,), scratch: (slow,), R1_EVO: (fast,), scratch_evo: (never,)},
                    columns=(TransferColumn("curve", "s-curve"),))
    assert check_claims([table5])[0].verdict == "disagrees"
    table5_tied = _table(5, {R1: (slow,), scratch: (slow,), R1_EVO: (never,),
                             scratch_evo: (fast,)}, columns=(TransferColumn("curve", "s-curve"),))
    assert check_claims([table5_tied])[0].verdict == "agrees"


def test_scratch_baseline_rows_have_no_paper_value():
    scratch = ModelRow("r1", True, scratch_baseline=True)
    table = _table(5, {scratch: (CellStats((), 1, 0),), R1_EVO: (CellStats((), 1, 0),)},
                   columns=(TransferColumn("curve", "s-curve"),))
    assert table.paper(scratch, TransferColumn("curve", "s-curve")) == NOT_IN_TABLE_V
    assert table.paper(R1_EVO, TransferColumn("curve", "s-curve")) == "46"


def test_markdown_and_csv_show_each_cell_beside_the_paper():
    table = _table(3, {R1_EVO: (CellStats((12.0, 14.0), 3, 2),), R0: (CellStats((), 3, 0),)},
                   columns=(ScenarioColumn("s-curve"),))
    lines = table_markdown(table).splitlines()
    assert lines[2] == "| Model | Scenario 2 (s-curve) ours | Scenario 2 (s-curve) paper |"
    assert lines[4].startswith("| R1 evo | 13 [12, 14] 2/3 | 12 |")
    assert lines[5] == "| R0 non evo | N/A 0/3 | 14 |"
    rows = list(csv.DictReader(io.StringIO(tables_csv([table]))))
    assert [(r["model"], r["column"], r["share"], r["median"], r["paper"]) for r in rows] == [
        ("R1 evo", "Scenario 2 (s-curve)", "0.667", "13", "12"),
        ("R0 non evo", "Scenario 2 (s-curve)", "0.000", "", "14")]


def test_table_four_has_two_statistics_per_cell_in_the_csv():
    stats = (CellStats((0.0, 3.0), 2, 1), CellStats((0.0, 2.0), 2, 1))
    rows = list(csv.DictReader(io.StringIO(tables_csv([_table(4, {R1_EVO: stats})]))))
    assert [(r["metric"], r["median"], r["ours"].split()[-1]) for r in rows] == [
        ("solutions", "1.5", "1/2"), ("distinct solutions", "1", "1/2")]

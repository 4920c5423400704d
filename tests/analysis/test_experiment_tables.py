import csv
import io

import pytest

from evofql.analysis.cells import ModelRow, ScenarioColumn, TransferColumn, scenario_number
from evofql.analysis.claims import NOT_SHOWN, check_claims
from evofql.analysis.paper_values import NOT_GIVEN, NOT_IN_TABLE_V, PAPER_VALUES
from evofql.analysis.statistics import (
    AttemptsCell,
    CellStats,
    bootstrap_median_interval,
    first_success,
)
from evofql.analysis.tables import Table, build_tables
from evofql.commands.reproduce import rich_table
from evofql.experiments.jobs import PlanSettings, plan_jobs
from evofql.report.csv_tables import tables_csv
from evofql.report.markdown_tables import claims_markdown, table_markdown
from evofql.report.page import table_html
from evofql.training.run_dir import ATTEMPT_FIELDS, RunDir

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


def test_attempts_cell_shows_the_km_median_censored_at_the_budget():
    assert AttemptsCell((), 50).text() == "no runs"
    assert AttemptsCell((None, None, None), 50).text() == "> 50 [> 50, > 50] 0/3"
    # 4 runs, firsts 2 and 6, two censored at 10: S = 3/4 after 2, 3/4 * 2/3 = 1/2 after 6.
    cell = AttemptsCell((2, None, 6, None), 10)
    assert cell.km.median == 6 and cell.text().startswith("6 [2, > 10]")
    assert cell.text().endswith(" 2/4")
    assert (cell.seeds, cell.succeeded) == (4, 2)


def test_solutions_cell_counts_zero_solutions_as_values():
    assert CellStats((), 0, 0).text() == "no runs"
    assert CellStats((0.0, 0.0), 2, 0).text() == "0 [0, 0] 0/2"
    assert CellStats((12.0, 14.0, 16.0), 5, 3).text().startswith("14 [")
    assert CellStats((1.0, 2.0), 2, 2).text().startswith("1.5 [")


def test_typed_cells_are_labelled_as_the_paper_names_them():
    assert ScenarioColumn("maze").label == "Scenario 3 (maze)"
    assert TransferColumn("s-curve", "maze").label == "Scenario 2 to 3"
    assert [r.label for r in (R0, R1_EVO)] == ["R0 non evo", "R1 evo"]
    assert ModelRow("r1", True, scratch_baseline=True).label == "R1 evo, from scratch (ours)"
    assert ScenarioColumn("heldout/zigzag.yaml").label == "zigzag (heldout/zigzag.yaml)"
    with pytest.raises(ValueError, match="unknown scenario 'corridor'"):
        scenario_number("corridor")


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
    assert check_claims(tables)[0].verdict == NOT_SHOWN  # nothing tested
    assert all(c.result is None for c in check_claims(tables)[0].comparisons)


def _table(number, cells, columns=(S1,)):
    return Table(number, "tuned", tuple(cells), tuple(columns),
                 {(r, c): s for r, s in cells.items() for c in columns})


FAST = AttemptsCell((1, 2, 1, 3, 2, 1, 2, 1), 50)
SLOW = AttemptsCell((None,) * 7 + (40,), 50)


def test_a_clear_difference_agrees_or_disagrees_with_the_claim():
    table3 = _table(3, {R0: (SLOW,), R1: (FAST,), R0_EVO: (SLOW,), R1_EVO: (SLOW,)})
    claim = check_claims([table3])[0]
    assert claim.verdict == "agrees" and claim.power_note == ""
    first, second = claim.comparisons
    assert first.label == "Scenario 1 (curve), non evo: R1 against R0"
    assert first.significant and first.for_claim and first.effect > 1
    assert not second.significant  # the same cells: no difference
    assert first.adjusted_p == pytest.approx(min(1.0, 2 * first.result.p_value))  # Holm, m=2
    reverse = _table(3, {R0: (FAST,), R1: (SLOW,), R0_EVO: (SLOW,), R1_EVO: (SLOW,)})
    assert check_claims([reverse])[0].verdict == "disagrees"
    both = _table(3, {R0: (FAST,), R1: (SLOW,), R0_EVO: (SLOW,), R1_EVO: (FAST,)})
    assert check_claims([both])[0].verdict == "mixed"


def test_a_small_difference_is_not_shown_and_gets_a_power_note():
    few_fast, few_slow = AttemptsCell((3, 5), 20), AttemptsCell((None, 9), 20)
    table3 = _table(3, {R0: (few_slow,), R1: (few_fast,), R0_EVO: (few_slow,),
                        R1_EVO: (few_fast,)})
    claim = check_claims([table3])[0]
    assert claim.verdict == NOT_SHOWN
    assert "with 80% power at α/m = 0.025 these comparisons detect a hazard ratio ≥" in (
        claim.power_note)
    assert "would need about" in claim.power_note
    assert all(c.detectable > claim.comparisons[0].effect for c in claim.comparisons)


def test_evolution_claim_compares_successes_paired_by_seed():
    seeds = tuple(range(6))
    many = CellStats((6.0, 8.0, 7.0, 9.0, 6.0, 7.0), 6, 6, seeds)
    few = CellStats((0.0, 1.0, 0.0, 0.0, 2.0, 1.0), 6, 3, seeds)
    table4 = _table(4, {R0: (few,), R1: (few,), R0_EVO: (many,), R1_EVO: (few,)})
    claim = check_claims([table4])[0]
    assert claim.verdict == "not shown at this sample size"  # 6 pairs: p = 2/64 before Holm
    evo_r0, evo_r1 = claim.comparisons
    assert evo_r0.test == "Wilcoxon signed-rank" and evo_r0.effect == 1.0
    assert evo_r0.result.p_value == pytest.approx(2 / 64)  # exact: all 6 differences > 0
    assert evo_r1.effect == 0.0 and evo_r1.for_claim is None and evo_r1.result.p_value == 1.0
    ten = tuple(range(10))
    table4 = _table(4, {R0: (CellStats((0.0,) * 10, 10, 0, ten),), R1: (few,),
                        R0_EVO: (CellStats((3.0,) * 10, 10, 10, ten),), R1_EVO: (few,)})
    claim = check_claims([table4])[0]
    assert claim.verdict == "agrees" and claim.comparisons[0].significant


def test_evo_and_non_evo_are_paired_by_their_seeds_not_by_their_order():
    """The same six counts, one cell's seeds in another order: pairing follows the seeds."""
    a = CellStats((1.0, 2.0, 3.0, 4.0, 5.0, 6.0), 6, 6, (0, 1, 2, 3, 4, 5))
    b = CellStats((5.0, 1.0, 0.0, 3.0, 2.0, 4.0), 6, 5, (4, 0, 1, 2, 3, 5))  # seed s: a - 1
    table4 = _table(4, {R0: (b,), R1: (b,), R0_EVO: (a,), R1_EVO: (b,)})
    evo_r0 = check_claims([table4])[0].comparisons[0]
    assert evo_r0.effect == 1.0 and evo_r0.result.n == (6, 6)


def test_transfer_claim_agrees_when_transfer_is_slower_and_disagrees_when_faster():
    scratch = ModelRow("r1", False, scratch_baseline=True)
    scratch_evo = ModelRow("r1", True, scratch_baseline=True)
    column = TransferColumn("curve", "s-curve")
    slower = _table(5, {R1: (SLOW,), scratch: (FAST,), R1_EVO: (SLOW,), scratch_evo: (SLOW,)},
                    columns=(column,))
    assert check_claims([slower])[0].verdict == "agrees"
    faster = _table(5, {R1: (FAST,), scratch: (SLOW,), R1_EVO: (SLOW,), scratch_evo: (SLOW,)},
                    columns=(column,))
    claim = check_claims([faster])[0]
    assert claim.verdict == "disagrees"
    assert claim.comparisons[0].label == ("Scenario 1 to 2, non evo: transferred against "
                                          "from scratch")


def test_scratch_baseline_rows_have_no_paper_value():
    scratch = ModelRow("r1", True, scratch_baseline=True)
    table = _table(5, {scratch: (AttemptsCell((None,), 5),), R1_EVO: (AttemptsCell((None,), 5),)},
                   columns=(TransferColumn("curve", "s-curve"),))
    assert table.paper(scratch, TransferColumn("curve", "s-curve")) == NOT_IN_TABLE_V
    assert table.paper(R1_EVO, TransferColumn("curve", "s-curve")) == "46"


def test_markdown_and_csv_show_each_cell_beside_the_paper():
    table = _table(3, {R1_EVO: (AttemptsCell((12, 14, None), 50),),
                       R0: (AttemptsCell((None, None, None), 50),)},
                   columns=(ScenarioColumn("s-curve"),))
    lines = table_markdown(table).splitlines()
    assert lines[2] == "| Model | Scenario 2 (s-curve) ours | Scenario 2 (s-curve) paper |"
    assert lines[4].startswith("| R1 evo | 14 [12, > 50] 2/3 | 12 |")
    assert lines[5] == "| R0 non evo | > 50 [> 50, > 50] 0/3 | 14 |"
    rows = list(csv.DictReader(io.StringIO(tables_csv([table]))))
    assert [(r["model"], r["share"], r["budget"], r["median"], r["ci_low"], r["ci_high"],
             r["paper"]) for r in rows] == [
        ("R1 evo", "0.667", "50", "14", "12", "", "12"),
        ("R0 non evo", "0.000", "50", "", "", "", "14")]


def test_table_four_has_two_statistics_per_cell_in_the_csv():
    stats = (CellStats((0.0, 3.0), 2, 1), CellStats((0.0, 2.0), 2, 1))
    rows = list(csv.DictReader(io.StringIO(tables_csv([_table(4, {R1_EVO: stats})]))))
    assert [(r["metric"], r["median"], r["ours"].split()[-1]) for r in rows] == [
        ("solutions", "1.5", "1/2"), ("distinct solutions", "1", "1/2")]
    without = Table(4, "tuned", (R1_EVO,), (S1,), {(R1_EVO, S1): stats[:1]}, distinct=False)
    assert without.metrics == ("solutions",) and "distinct" not in without.ours(R1_EVO, S1)
    assert len(list(csv.DictReader(io.StringIO(tables_csv([without]))))) == 1


def test_claims_markdown_gives_each_verdict_its_tests():
    table3 = _table(3, {R0: (SLOW,), R1: (FAST,), R0_EVO: (SLOW,), R1_EVO: (SLOW,)})
    text = claims_markdown(check_claims([table3]))
    assert "### tuned: R1 needs fewer attempts than R0 (Table III): **agrees**" in text
    assert "| Scenario 1 (curve), non evo: R1 against R0 | 8 + 8 runs, 9 successes | z = " in text


def _finish(job, outcomes):
    """A finished run of ``job`` whose attempts end as ``outcomes`` (no simulation)."""
    run = RunDir(job.run_dir)
    run.write_config(job.config, {})
    run.write_attempts([dict.fromkeys(ATTEMPT_FIELDS, 0) | {"attempt": i, "outcome": outcome}
                        for i, outcome in enumerate(outcomes, start=1)])
    run.finish({"num_attempts": len(outcomes)})


def test_fidelity_rows_are_paper_only_beside_the_paper_values_and_out_of_the_claims(tmp_path):
    settings = PlanSettings(presets=("paper", "tuned"), scenarios=("curve", "s-curve"),
                            tables=(3, 4), num_seeds=2, num_attempts=3, fidelity=True)
    jobs = plan_jobs(settings, tmp_path)
    for job in jobs:  # the fidelity runs succeed at once, the others never
        _finish(job, ["success"] * 3 if job.fidelity else ["collision"] * 3)
    tables = build_tables(settings, jobs, distinct=False)
    classic = (ModelRow("r1", False, flow_method="classic"),
               ModelRow("r1", True, flow_method="classic"))
    assert [(t.number, t.preset) for t in tables] == [(3, "paper"), (4, "paper"),
                                                      (3, "tuned"), (4, "tuned")]
    for table in tables:
        assert table.rows == ((R0, R1, R0_EVO, R1_EVO) + (classic if table.preset == "paper"
                                                          else ()))
    paper3 = tables[0]
    s2 = ScenarioColumn("s-curve")
    assert classic[1].label == "R1 evo, classic HS flow (the paper's perception)"
    assert paper3.ours(classic[1], s2) == "1 [1, 1] 2/2"
    assert paper3.ours(R1_EVO, s2).startswith("> 3")
    assert paper3.paper(classic[1], s2) == paper3.paper(R1_EVO, s2) == "12"
    markdown = table_markdown(paper3)
    assert "| R1 evo, classic HS flow (the paper's perception) | 1 [1, 1] 2/2 | not given |" \
        in markdown
    assert "classic" not in table_markdown(tables[2])
    models = {r["model"] for r in csv.DictReader(io.StringIO(tables_csv(tables)))
              if r["preset"] == "paper"}
    assert "R1 non evo, classic HS flow (the paper's perception)" in models
    assert "classic HS flow" in table_html(paper3) and "classic" not in table_html(tables[2])
    assert rich_table(paper3).row_count == 6 and rich_table(tables[2]).row_count == 4
    for claim in check_claims(tables):  # the main rows only: nothing succeeded there
        assert claim.verdict == NOT_SHOWN
        assert not any("classic" in c.label for c in claim.comparisons)
        assert len(claim.comparisons) == 2 * 2


def test_an_overall_verdict_says_which_scenarios_it_rests_on():
    """R1 is faster in curve, and the same as R0 in s-curve: the claim agrees overall, on
    curve, and is not shown on s-curve."""
    s2 = ScenarioColumn("s-curve")
    cells = {(R1, S1): (FAST,), (R0, S1): (SLOW,), (R1_EVO, S1): (FAST,), (R0_EVO, S1): (SLOW,),
             (R1, s2): (SLOW,), (R0, s2): (SLOW,), (R1_EVO, s2): (SLOW,), (R0_EVO, s2): (SLOW,)}
    table = Table(3, "tuned", (R0, R1, R0_EVO, R1_EVO), (S1, s2), cells)
    claim = check_claims([table])[0]
    assert claim.verdict == "agrees"
    assert claim.by_scenario() == [(S1.label, "agrees"), (s2.label, NOT_SHOWN)]

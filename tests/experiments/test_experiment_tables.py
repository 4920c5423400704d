import pytest

from evofql.experiments.tables import (
    NOT_GIVEN,
    PAPER_VALUES,
    SCRATCH_SUFFIX,
    CellStats,
    Table,
    bootstrap_median_interval,
    check_claims,
    first_success,
)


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
    assert CellStats((12.0, 14.0, 16.0), 5, 3).text().endswith("3/5")
    assert CellStats((12.0, 14.0, 16.0), 5, 3).text().startswith("14 [")


def test_paper_values_are_what_the_text_gives():
    assert PAPER_VALUES[3][("R0 evo", "Scenario 3")] == "15"
    assert PAPER_VALUES[3][("R1 evo", "Scenario 2")] == "12"
    assert PAPER_VALUES[3][("R1 non evo", "Scenario 2")] == NOT_GIVEN
    assert PAPER_VALUES[5][("R1 evo", "Scenario 1 to 2")] == "46"
    assert PAPER_VALUES[4] == {}


def _table(number, rows, cells):
    return Table(number, "tuned", tuple(rows), ("Scenario 1 (curve)",),
                 {(r, "Scenario 1 (curve)"): c for r, c in cells.items()})


def test_claims_are_checked_both_ways():
    fast, slow, never = CellStats((5.0,), 2, 1), CellStats((20.0,), 2, 1), CellStats((), 2, 0)
    table3 = _table(3, ["R0 non evo", "R1 non evo", "R0 evo", "R1 evo"],
                    {"R0 non evo": (slow,), "R1 non evo": (fast,), "R0 evo": (fast,),
                     "R1 evo": (never,)})
    claim = check_claims([table3])[0]
    assert claim.verdict == "mixed"
    many, few = CellStats((4.0, 6.0), 2, 2), CellStats((0.0, 1.0), 2, 1)
    table4 = _table(4, ["R0 non evo", "R1 non evo", "R0 evo", "R1 evo"],
                    {"R0 non evo": (few, few), "R1 non evo": (few, few),
                     "R0 evo": (many, many), "R1 evo": (many, many)})
    assert check_claims([table4])[0].verdict == "agrees"
    table5 = _table(5, ["R1 non evo", "R1 non evo" + SCRATCH_SUFFIX, "R1 evo",
                        "R1 evo" + SCRATCH_SUFFIX],
                    {"R1 non evo": (fast,), "R1 non evo" + SCRATCH_SUFFIX: (slow,),
                     "R1 evo": (fast,), "R1 evo" + SCRATCH_SUFFIX: (never,)})
    assert check_claims([table5])[0].verdict == "disagrees"


@pytest.mark.parametrize("number", [3, 5])
def test_paper_lookup_marks_our_own_rows(number):
    table = _table(number, ["R1 evo" + SCRATCH_SUFFIX], {"R1 evo" + SCRATCH_SUFFIX: ()})
    assert table.paper("R1 evo" + SCRATCH_SUFFIX, "Scenario 1 (curve)") == "(not in Table V)"

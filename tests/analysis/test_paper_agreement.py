"""The paper's numbers against ours: the rule of :mod:`evofql.analysis.paper_agreement`."""

from evofql.analysis.cells import ModelRow, ScenarioColumn
from evofql.analysis.paper_agreement import paper_agreements, reproduces
from evofql.analysis.statistics import AttemptsCell
from evofql.analysis.tables import Table


def test_a_number_reproduces_within_the_km_interval_and_na_only_without_a_success():
    early = AttemptsCell((1, 2, 2, 3, 5, 8, 12, 13, 20, 30), 50)
    low, high = early.km.median_interval
    assert reproduces(str(low), early) and reproduces(str(high), early)
    assert not reproduces(str(high + 1), early) and not reproduces("N/A", early)
    never = AttemptsCell((None,) * 10, 50)
    assert reproduces("N/A", never) and not reproduces("12", never)
    assert reproduces("60", never)  # '> 50 [> 50, > 50]': open above
    rare = AttemptsCell((None,) * 9 + (40,), 50)
    assert not reproduces("N/A", rare)
    assert not reproduces("N/A", AttemptsCell((), 50))  # no finished run: nothing


def test_the_reason_tells_the_flow_from_the_rest():
    r1, r1_classic = ModelRow("r1", True), ModelRow("r1", True, flow_method="classic")
    r0 = ModelRow("r0", True)
    s2, s3 = ScenarioColumn("s-curve"), ScenarioColumn("maze")
    fast = AttemptsCell((1, 1, 2, 2, 2, 3, 3, 4, 5, 5), 50)
    slow = AttemptsCell((5, 8, 10, 11, 12, 12, 13, 14, 20, 25), 50)
    cells = {(r1, s2): (fast,), (r1_classic, s2): (slow,), (r1, s3): (fast,),
             (r1_classic, s3): (fast,), (r0, s2): (fast,), (r0, s3): (fast,)}
    table = Table(3, "paper", (r0, r1, r1_classic), (s2, s3), cells)
    found = {(c.row, c.column): c for c in paper_agreements([table])}
    # The paper: R1 evo 12 on s-curve, N/A on the maze; R0 evo 28 and 15.
    assert found[(r1, s2)].reason == "flow" and found[(r1, s2)].classic_reproduced
    assert found[(r1, s3)].reason == "not the flow alone"
    assert found[(r0, s2)].reason == "no classic row" and found[(r0, s2)].classic is None
    assert not any(c.row.flow_method for c in found.values())
    assert paper_agreements([Table(3, "tuned", (r1,), (s2,), {(r1, s2): (fast,)})]) == []


def test_a_paper_classic_reproduction_fills_the_classic_column_of_every_cell():
    """The cells of a ``paper-classic`` reproduction stand beside every cell, R0 and Table V
    too, before the fidelity rows; a cell of it without a finished run stands nowhere."""
    r1, r1_classic = ModelRow("r1", True), ModelRow("r1", True, flow_method="classic")
    r0 = ModelRow("r0", True)
    s2, s3 = ScenarioColumn("s-curve"), ScenarioColumn("maze")
    fast = AttemptsCell((1, 1, 2, 2, 2, 3, 3, 4, 5, 5), 50)
    slow = AttemptsCell((5, 8, 10, 11, 12, 12, 13, 14, 20, 25), 50)
    never = AttemptsCell((None,) * 10, 50)
    paper = Table(3, "paper", (r0, r1, r1_classic), (s2, s3),
                  {(r1, s2): (fast,), (r1_classic, s2): (fast,), (r1, s3): (fast,),
                   (r1_classic, s3): (fast,), (r0, s2): (fast,), (r0, s3): (fast,)})
    classic = Table(3, "paper-classic", (r0, r1), (s2, s3),
                    {(r1, s2): (slow,), (r1, s3): (AttemptsCell((), 50),),
                     (r0, s2): (never,), (r0, s3): (slow,)})
    found = {(c.row, c.column): c for c in paper_agreements([paper], [classic])}
    assert found[(r1, s2)].classic is slow and found[(r1, s2)].reason == "flow"
    assert found[(r1, s3)].classic is fast  # no finished run there: the fidelity row
    assert found[(r0, s2)].classic is never and found[(r0, s2)].reason == "not the flow alone"
    assert found[(r0, s3)].classic is slow and found[(r0, s3)].reason == "not the flow alone"
    tuned = Table(3, "tuned", (r0,), (s2, s3), {(r0, s2): (slow,), (r0, s3): (slow,)})
    assert paper_agreements([paper], [tuned]) == paper_agreements([paper])

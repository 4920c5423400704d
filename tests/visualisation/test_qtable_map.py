"""``evofql view-table``: a Q-table's rules arranged by their parts, each rule's greedy action,
and one-line errors for what is not a table."""

from pathlib import Path

import numpy as np
import pytest

from evofql.cli import main
from evofql.perception.fuzzy import rule_labels
from evofql.visualisation.qtable_map import greedy_actions, rule_grid

RESULTS = Path(__file__).resolve().parents[2] / "results"


def test_a_navigator_s_rules_are_every_flow_sonar_bearing_and_mode():
    labels = rule_labels(3, 3, stall=True, sonar=True)
    grid = rule_grid(labels)
    assert (len(grid.flow), len(grid.sonar), len(grid.bearing), len(grid.mode)) == (8, 8, 3, 2)
    assert grid.flow[0] == "TTT" and grid.sonar[1] == "FFN" and grid.bearing == ("L", "A", "R")
    assert grid.mode == ("S", "F")
    for (flow, sonar, bearing, mode), row in grid.index.items():
        assert labels[row] == f"{flow}/{sonar}/{bearing}/{mode}"
    table_1 = rule_grid(rule_labels(3))
    assert (table_1.sonar, table_1.bearing, table_1.mode) == (("",), ("",), ("",))
    assert table_1.index[("DTD", "", "", "")] == 5
    only_bearing = rule_grid(rule_labels(3, 5))
    assert only_bearing.bearing == ("LL", "L", "A", "R", "RR") and only_bearing.sonar == ("",)


@pytest.mark.parametrize(("labels", "message"), [
    (["TT/L", "TT"], "do not all have the same parts"),
    (["TT/X", "TD/X"], "neither sonar patterns, bearing sets nor modes"),
    (["TT/L", "TT/L"], "named twice"),
    (["TT/L", "TD/R", "DT/L"], "not every combination"),
])
def test_labels_of_another_shape_are_refused(labels, message):
    with pytest.raises(ValueError, match=message):
        rule_grid(labels)


def test_the_greedy_action_is_the_largest_value_and_ties_have_none():
    q = np.array([[0.0, 0.0, 0.0], [1.0, 3.0, 3.0], [-1.0, -2.0, -0.5], [2e-9, 2e-9, 2e-9]])
    assert greedy_actions(q).tolist() == [-1, 1, 2, -1]


@pytest.mark.parametrize("run", [
    "navigator-round-2/runs/layouts/full/seed-11", "tables/runs/paper/curve/r1-evo/seed-00"])
def test_view_table_draws_a_committed_run_s_table(run, tmp_path, capsys):
    out = tmp_path / "table.png"
    assert main(["view-table", str(RESULTS / run), "--out", str(out)]) == 0
    assert capsys.readouterr().out == f"wrote {out}\n"
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_view_table_refuses_what_is_no_table_in_one_line(tmp_path, capsys):
    assert main(["view-table", str(tmp_path), "--out", str(tmp_path / "a.png")]) == 2
    assert "no Q-table there" in capsys.readouterr().err
    broken = tmp_path / "qtable.json"
    broken.write_text('{"format": "evofql-qtable", "q": [[1, 2]], "rules": ["TTT"]}')
    assert main(["view-table", str(broken), "--out", str(tmp_path / "a.png")]) == 2
    error = capsys.readouterr().err
    assert "do not name the rows and columns of its 1 × 2 'q'" in error
    assert error.count("\n") == 1 and not (tmp_path / "a.png").exists()

"""Grouping runs by provenance against the reproduction's (evofql.report.provenance_section)."""

from evofql.report.provenance_section import check_provenance, provenance_html
from evofql.training.run_dir import RunDir

PLAN = {"evofql": "0.3.0", "git_commit": "aaa", "python": "3.12.1", "numpy": "2.1.0"}


def _run(tmp_path, name, provenance):
    run = RunDir(tmp_path / name)
    if provenance is not None:
        run.write_config({"seed": 0}, provenance)
    return run


def test_runs_are_grouped_by_provenance_most_runs_first(tmp_path):
    newer = {**PLAN, "numpy": "2.2.0"}
    runs = {"a": _run(tmp_path, "a", PLAN), "b": _run(tmp_path, "b", newer),
            "c": _run(tmp_path, "c", newer), "d": _run(tmp_path, "d", None)}
    check = check_provenance(PLAN, runs)
    assert check.num_runs == 4
    assert check.differing == ((newer, ("b", "c")), (None, ("d",)))
    text = provenance_html(check)
    assert "3 of 4 finished runs differ" in text
    assert "2 runs (b, c): NumPy 2.2.0 (reproduction: 2.1.0)</li>" in text
    assert "1 run (d): no provenance recorded" in text


def test_agreement_and_a_plan_without_provenance(tmp_path):
    same = check_provenance(PLAN, {"a": _run(tmp_path, "a", PLAN)})
    assert same.differing == ()
    assert "All 1 finished runs were made with these versions." in provenance_html(same)
    unrecorded = provenance_html(check_provenance(None, {"a": _run(tmp_path, "b", PLAN)}))
    assert "plan.json records no provenance" in unrecorded
    assert "1 run (a): evofql 0.3.0, commit aaa, Python 3.12.1, NumPy 2.1.0" in unrecorded

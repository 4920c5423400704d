"""The learners' table within 50 and 500 attempts, on hand-made run directories
(evofql.analysis.learners_table)."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import pytest

from evofql.analysis import learners_table as lt
from evofql.experiments import learner_runs as lr
from evofql.report import learners_markdown as lm
from evofql.training.run_dir import ATTEMPT_FIELDS


def write_run(root: Path, budget: int, learner: str, scenario: str, seed: int,
              successes: set[int], *, finished: bool = True) -> Path:
    path = root / f"attempts-{budget}" / learner / scenario / f"seed-{seed:02d}"
    path.mkdir(parents=True)
    with open(path / "attempts.csv", "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=ATTEMPT_FIELDS)
        writer.writeheader()
        for attempt in range(1, budget + 1):
            writer.writerow({"attempt": attempt, "num_steps": 10, "sim_time_s": 1.0,
                             "outcome": "success" if attempt in successes else "collision",
                             "path_length_m": 1.0, "min_target_distance_m": 1.0,
                             "final_target_distance_m": 1.0, "reward_sum": 0.0,
                             "evolved": 0, "num_safety_steps": 0})
    if finished:
        (path / "finished.json").write_text(json.dumps({"num_attempts": budget}))
    return path


def test_within_50_comes_from_the_500_attempt_runs_and_is_censored_at_50(tmp_path):
    for seed in range(4):  # successes at 20 (seeds 0, 1) and only at 300 (seeds 2, 3)
        write_run(tmp_path, 500, "ppo-features", "curve", seed, {20} if seed < 2 else {300})
    runs = lr.learner_runs(tmp_path)
    first, count = lt.cells(runs, "ppo-features", "curve", 50)
    assert first.first_successes == (20, 20, None, None) and first.budget == 50
    assert count.values == (1.0, 1.0, 0.0, 0.0) and count.succeeded == 2
    first, count = lt.cells(runs, "ppo-features", "curve", 500)
    assert first.first_successes == (20, 20, 300, 300)
    assert first.text() == "20 [20, 300] 4/4"  # S falls to ½ at attempt 20


def test_a_horizon_longer_than_every_run_has_no_cell_and_unfinished_runs_do_not_count(
        tmp_path):
    write_run(tmp_path, 50, "fql-paper", "maze", 0, {3})
    write_run(tmp_path, 50, "fql-paper", "maze", 1, {3}, finished=False)
    runs = lr.learner_runs(tmp_path)
    assert [r.seed for r in runs] == [0]
    assert lt.cells(runs, "fql-paper", "maze", 500) is None


def test_prefix_matches_compares_each_short_run_with_the_long_run_of_its_seed(tmp_path):
    write_run(tmp_path, 500, "fql-evofql", "curve", 0, {2, 60})
    write_run(tmp_path, 50, "fql-evofql", "curve", 0, {2})      # same first 50 attempts
    write_run(tmp_path, 500, "fql-evofql", "curve", 1, {5})
    write_run(tmp_path, 50, "fql-evofql", "curve", 1, {6})      # differs
    assert lt.prefix_matches(lr.learner_runs(tmp_path)) == (1, 2)


def test_the_markdown_orders_the_learners_and_says_what_matched(tmp_path):
    write_run(tmp_path, 50, "fql-paper", "curve", 0, {1})
    write_run(tmp_path, 50, "ppo-image", "curve", 0, set())
    write_run(tmp_path, 50, "zz-other", "s-curve", 0, set())
    lines = lm.learners_markdown(tmp_path)
    rows = [line for line in lines if line.startswith("| `")]
    assert [row.split(" | ")[0] for row in rows] == ["| `ppo-image`", "| `fql-paper`",
                                                     "| `zz-other`"]
    assert "| `fql-paper` | `curve` | 1 [1, 1] 1/1 | 1 [1, 1] 1/1 | – | – |" in rows
    assert not any("Bit for bit" in line for line in lines)


def test_the_seed_by_seed_table_holds_each_long_runs_successes_and_first_success(tmp_path):
    write_run(tmp_path, 500, "ppo-features", "curve", 0, set())
    write_run(tmp_path, 500, "ppo-features", "curve", 2, {30, 31, 400})
    write_run(tmp_path, 500, "fql-paper", "curve", 1, {3})
    write_run(tmp_path, 50, "fql-paper", "curve", 0, {1})  # too short for the table
    runs = lr.learner_runs(tmp_path)
    assert lt.per_seed(runs, "ppo-features", "curve", 500) == {0: (0, None), 2: (3, 30)}
    lines = lm.per_seed_markdown(runs, ["curve"], 500)
    assert "| learner | scenario | seed 0 | seed 1 | seed 2 |" in lines
    assert "| `ppo-features` | `curve` | 0 (–) |  | 3 (30) |" in lines
    assert "| `fql-paper` | `curve` |  | 1 (3) |  |" in lines
    assert lm.per_seed_markdown(runs, ["curve"], 5000) == []


def test_a_misnamed_directory_is_refused_with_its_path(tmp_path):
    bad = write_run(tmp_path, 50, "ppo-features", "curve", 0, set())
    bad.rename(bad.with_name("seed-x"))
    with pytest.raises(ValueError, match="seed-x"):
        lr.learner_runs(tmp_path)


def test_export_copies_the_compact_files_and_names_the_evaluated_run_relatively(tmp_path):
    from evofql.cli import main

    source, target = tmp_path / "runs", tmp_path / "results" / "learners"
    run = write_run(source, 50, "ppo-features", "maze", 3, {7})
    (run / "config.json").write_text(json.dumps({"learner": "ppo", "scenario": "maze",
                                                 "provenance": {"evofql": "0"}}))
    (run / "ppo-model.zip").write_bytes(b"model")
    (run / "trajectories").mkdir()
    (run / "evaluation").mkdir()
    (run / "evaluation" / "episodes.csv").write_text("episode,outcome\n1,success\n")
    (run / "evaluation" / "evaluation.json").write_text(json.dumps(
        {"run_dir": str(run), "scenario": "maze", "success_rate": 1.0}))
    write_run(source, 50, "ppo-features", "maze", 4, set(), finished=False)
    assert main(["export", str(source), str(target)]) == 0
    copied = target / "attempts-50" / "ppo-features" / "maze" / "seed-03"
    assert sorted(p.name for p in copied.iterdir()) == [
        "attempts.csv", "config.json", "evaluation", "finished.json", "ppo-model.zip"]
    assert not (target / "attempts-50" / "ppo-features" / "maze" / "seed-04").exists()
    evaluation = json.loads((copied / "evaluation" / "evaluation.json").read_text())
    assert evaluation["run_dir"] == "attempts-50/ppo-features/maze/seed-03"
    assert json.loads((copied / "config.json").read_text())["learner"] == "ppo"
    assert lr.learner_runs(target)[0].attempts() == lr.learner_runs(source)[0].attempts()


def test_export_of_a_directory_that_is_neither_kind_says_so(tmp_path):
    from evofql.experiments.learner_runs import export_learner_runs

    with pytest.raises(ValueError, match="neither an experiment directory nor"):
        export_learner_runs(tmp_path, tmp_path / "out")


def test_only_the_reproductions_that_lend_runs_are_named(tmp_path, monkeypatch):
    write_run(tmp_path / "learners", 50, "ppo-image", "curve", 0, set())
    lent = write_run(tmp_path / "lent", 50, "fql-paper", "curve", 0, {2})
    other = write_run(tmp_path / "other", 50, "fql-paper", "zigzag", 0, {2})
    lenders = {tmp_path / "tables": [lr.LearnerRun(50, "fql-paper", "curve", 0, lent)],
               tmp_path / "heldout": [lr.LearnerRun(50, "fql-paper", "zigzag", 0, other)]}
    monkeypatch.setattr(lr, "reproduction_runs", lambda path: lenders[path])
    lines = lm.learners_markdown(tmp_path / "learners", list(lenders))
    legend = next(line for line in lines if "budgets present" in line)
    assert "(`results/tables`)." in legend and "heldout" not in legend
    assert "| `fql-paper` | `curve` | 2 [2, 2] 1/1 | 1 [1, 1] 1/1 | – | – |" in lines
    assert not any("`zigzag`" in line for line in lines)


def test_the_navigator_is_compared_with_each_other_learner_censoring_runs_without_success(
        tmp_path):
    for seed in range(5):  # the navigator first succeeds at 1 every seed, PPO never
        write_run(tmp_path, 50, "fql-evofql", "curve", seed, {1, 2})
        write_run(tmp_path, 50, "ppo-image", "curve", seed, set())
    write_run(tmp_path, 50, "ppo-image", "s-curve", 0, set())  # no navigator run there
    runs = lr.learner_runs(tmp_path)
    found = lt.navigator_comparisons(runs, ["curve", "s-curve"])
    assert [c.label for c in found] == [
        "`curve` within 50: `fql-evofql` against `ppo-image`, first success",
        "`curve` within 50: `fql-evofql` against `ppo-image`, successes"]
    survival, counts = found
    # all 5 first successes at attempt 1 in the navigator's cell, 5 runs censored at 50:
    # O − E = 5 − 5·5/10 = 2.5, V = 5·½·½·5/9 = 25/36, Peto's HR = exp(2.5 / (25/36))
    assert survival.result.hazard_ratio == pytest.approx(math.exp(3.6))
    assert survival.result.num_events == 5 and survival.for_claim
    assert counts.result.rank_biserial == 1.0 and counts.for_claim
    low, high = sorted(found, key=lambda c: c.result.p_value)  # Holm over the two
    assert low.adjusted_p == pytest.approx(min(1, 2 * low.result.p_value))
    assert high.adjusted_p == pytest.approx(max(low.adjusted_p, high.result.p_value))
    lines = lm.learners_markdown(tmp_path)
    assert any(line.startswith("| `curve` within 50: `fql-evofql` against `ppo-image`, "
                               "first success | 5 + 5 runs, 5 successes |") for line in lines)


def test_without_the_navigators_runs_nothing_is_compared(tmp_path):
    write_run(tmp_path, 50, "ppo-image", "curve", 0, set())
    write_run(tmp_path, 50, "fql-paper", "curve", 0, {1})
    runs = lr.learner_runs(tmp_path)
    assert lt.navigator_comparisons(runs, ["curve"]) == []
    assert not any("against the other learners" in line
                   for line in lm.learners_markdown(tmp_path))

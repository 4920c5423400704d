"""A run's wall time from its files' modification times (evofql.experiments.wall_time): worked
out by hand on files whose times are set, checked against a clock around a real run, carried
by the export and summed in docs/results.md."""

import json
import os
import time

import numpy as np
import pytest

from evofql.experiments.export import export_experiment, seed_from_results
from evofql.experiments.wall_time import (
    TIMING_FILE,
    measure_run,
    read_timing,
    wall_time_markdown,
)
from evofql.learners.fql.config import TrainConfig
from evofql.learners.fql.run import TrainingRun
from evofql.training.files import RunFileError
from evofql.training.run_dir import ATTEMPT_FIELDS, RunDir

SECOND = 10**9


def _run_with_times(tmp_path, times_s, steps=(10, 20, 30)):
    """A run directory of ``len(steps)`` attempts whose config, start records and
    trajectories have the modification times ``times_s`` (config, then start and trajectory
    of each attempt)."""
    run = RunDir(tmp_path / "run")
    run.write_config({"seed": 0}, {"evofql": "test"})
    run.write_attempts([{name: 0 for name in ATTEMPT_FIELDS} | {
        "attempt": i, "outcome": "timeout", "num_steps": n}
        for i, n in enumerate(steps, start=1)])
    paths = [run.file(RunDir.CONFIG)]
    for attempt in range(1, len(steps) + 1):
        run.write_start(attempt, np.zeros((8, 4)), {"state": 0})
        run.write_trajectory(attempt, [])
        paths += [run.start_file(attempt), run.trajectory_file(attempt)]
    base = 1_800_000_000 * SECOND
    for path, t in zip(paths, times_s, strict=True):
        os.utime(path, ns=(base + int(t * SECOND), base + int(t * SECOND)))
    return run


def test_each_attempt_counts_from_the_previous_ones_end_and_a_break_is_left_out(tmp_path):
    # attempt 1: 0.5 s making the simulator, 10 s driving; attempt 2: 0.1 + 10 s;
    # attempt 3 resumed after a 300 s break (left out), then 5 s.
    run = _run_with_times(tmp_path, [0, 0.5, 10.5, 10.6, 20.6, 320.6, 325.6])
    assert measure_run(run) == {"wall_time_s": pytest.approx(25.6), "num_attempts": 3,
                                "num_breaks": 1, "num_steps": 60,
                                "method": "file modification times "
                                          "(evofql.experiments.wall_time)",
                                "attempt_end_s": pytest.approx([10.5, 20.6, 25.6]),
                                "attempt_breaks": [0, 0, 1]}
    assert measure_run(run, max_break_s=400.0)["wall_time_s"] == pytest.approx(325.6)


def test_a_run_without_its_records_or_with_files_touched_since_is_not_timed(tmp_path):
    run = _run_with_times(tmp_path, [0, 0.5, 10.5, 10.6, 20.6, 20.7, 30.7])
    os.utime(run.trajectory_file(2), ns=(0, 0))  # the trajectory now "ends" before it began
    assert measure_run(run) is None
    run.start_file(3).unlink()
    assert measure_run(run) is None


def test_the_times_of_a_real_run_lie_within_a_clock_around_it(tmp_path):
    config = TrainConfig(scenario="curve", num_attempts=2, time_limit_s=2.0, seed=3)
    began = time.time()
    TrainingRun(config, tmp_path / "run").run()
    elapsed_s = time.time() - began
    timing = measure_run(RunDir(tmp_path / "run"))
    rows = RunDir(tmp_path / "run").read_attempts()
    assert timing["num_attempts"] == 2 and timing["num_breaks"] == 0
    assert timing["num_steps"] == sum(int(row["num_steps"]) for row in rows) > 0
    assert 0 < timing["wall_time_s"] <= elapsed_s + 0.05


def test_a_damaged_timing_file_is_named(tmp_path):
    run = RunDir(tmp_path)
    (tmp_path / TIMING_FILE).write_text(json.dumps({"wall_time_s": "soon"}))
    with pytest.raises(RunFileError, match="damaged run timing"):
        read_timing(run)


def test_the_table_sums_each_group_and_all(tmp_path):
    def doc(seconds, steps, breaks=0):
        return {"wall_time_s": seconds, "num_attempts": 5, "num_breaks": breaks,
                "num_steps": steps}

    table = wall_time_markdown({"A": [doc(3600, 1000), doc(1800, 500, breaks=1)],
                                "B": [None, doc(7200, 1000)]})
    assert table[2] == "| A | 2 of 2 | 1 | 1.5 | 45.0 | 3600.0 |"
    assert table[3] == "| B | 1 of 2 | 0 | 2.0 | 120.0 | 7200.0 |"
    assert table[4] == "| all | 3 of 4 | 1 | 3.5 | 60.0 | 5040.0 |"
    assert wall_time_markdown({"A": [None]}) == []


def test_the_export_carries_each_runs_wall_time_and_the_document_sums_it(
        tiny_reproduction, tmp_path):
    from evofql.report.results_doc import results_markdown
    out, _ = tiny_reproduction
    target = tmp_path / "results" / "tables"
    export_experiment(out, target)
    runs = sorted(p.parent for p in target.rglob("finished.json"))
    assert len(runs) == 10
    for run in runs:
        source = RunDir(out / run.relative_to(target))
        assert read_timing(RunDir(run)) == measure_run(source)
    # seeded back and exported again, where no trajectory is left to time: kept as it was
    seeded = tmp_path / "seeded"
    seed_from_results(target, seeded)
    again = tmp_path / "again" / "tables"
    export_experiment(seeded, again)
    for run in runs:
        assert (again / run.relative_to(target) / TIMING_FILE).read_bytes() == (
            run / TIMING_FILE).read_bytes()
    document = results_markdown(target.parent)
    assert "| Runs | timed | breaks left out | run-hours |" in document
    assert "| Tables III–IV | 8 of 8 | 0 |" in document
    assert "| Table V | 2 of 2 | 0 |" in document and "| all | 10 of 10 | 0 |" in document
    from evofql.report.page import write_report

    page = write_report(target, max_videos=0).read_text(encoding="utf-8")
    assert "<h2>Wall time</h2>" in page
    assert "<tr><td>all</td><td>10 of 10</td><td>0</td>" in page

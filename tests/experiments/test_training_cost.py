"""A run's learning curve on a benchmark (``evofql benchmark RUN --at-attempts N ...``): each
point drives the table the run began attempt N with, and the cost to a success rate is
counted from the attempts before it."""

import csv
import shutil

import numpy as np
import pytest

from evofql.analysis.benchmark import rate, read_benchmark
from evofql.analysis.training_cost import CurvePoint, LearningCurve, learning_curves
from evofql.cli import main
from evofql.experiments.benchmark_run import cell_policy
from evofql.experiments.wall_time import measure_run
from evofql.learners.fql.presets import preset_config
from evofql.learners.fql.run import TrainingRun
from evofql.training.run_dir import RunDir

TINY = ["--suite", "validation", "--per-family", "1", "--episodes", "1", "--time-limit", "2",
        "--quiet", "--workers", "1"]


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    """A finished run of three attempts of at most 2 s."""
    directory = tmp_path_factory.mktemp("trained") / "run"
    TrainingRun(preset_config("evofql", num_attempts=3, time_limit_s=2.0, seed=2),
                directory).run()
    return directory


@pytest.fixture(scope="module")
def curve_benchmark(trained, tmp_path_factory):
    out = tmp_path_factory.mktemp("benchmark") / "curve"
    assert main(["benchmark", str(trained), "--at-attempts", "1", "3", "4", *TINY,
                 "--out", str(out)]) == 0
    return out


def _steps(run_dir):
    with open(run_dir / "attempts.csv", newline="") as handle:
        return [int(row["num_steps"]) for row in csv.DictReader(handle)]


def test_each_point_drives_the_table_its_attempt_began_with(trained, curve_benchmark):
    results = read_benchmark(curve_benchmark)
    subjects = results.plan.subjects
    assert [s.label.rsplit(", ", 1)[1] for s in subjects] == [
        "before attempt 1", "before attempt 3", "before attempt 4"]
    steps = _steps(trained)
    assert [s.trained_steps for s in subjects] == [0, sum(steps[:2]), sum(steps)]
    run = RunDir(trained)
    for subject, expected in zip(subjects, (run.read_start(1)["q"], run.read_start(3)["q"],
                                            run.load_qtable(num_rules=8, num_actions=4)),
                                 strict=True):
        agent, _ = cell_policy(subject, seed=0)
        np.testing.assert_array_equal(agent.controller.q, expected)
    assert not np.any(run.read_start(1)["q"])  # a run from scratch starts from zeros
    assert subjects[0].trained_s == 0.0 and subjects[2].trained_s == pytest.approx(
        measure_run(run)["wall_time_s"])


def test_an_export_keeps_the_tables_and_the_times_of_the_points_asked_for(
        trained, curve_benchmark, tmp_path):
    """``evofql export --starts``: the export keeps those attempts' start records and the
    time at each attempt's end, so a learning curve judged from it is the run's own."""
    runs = tmp_path / "runs" / "attempts-3" / "fql" / "curve" / "seed-02"
    shutil.copytree(trained, runs)  # copy2: the files' times stay the run's
    assert main(["export", str(tmp_path / "runs"), str(tmp_path / "results"),
                 "--starts", "1", "3"]) == 0
    exported = tmp_path / "results" / runs.relative_to(tmp_path / "runs")
    assert sorted(p.name for p in (exported / "starts").iterdir()) == [
        "attempt-0001.json", "attempt-0003.json"]
    assert not (exported / "trajectories").exists()
    out = tmp_path / "benchmark"
    assert main(["benchmark", str(exported), "--at-attempts", "1", "3", "4", *TINY,
                 "--out", str(out)]) == 0
    ours = read_benchmark(out).plan.subjects
    theirs = read_benchmark(curve_benchmark).plan.subjects
    assert [(s.trained_steps, s.trained_s) for s in ours] == [
        (s.trained_steps, s.trained_s) for s in theirs]
    assert ours[1].trained_s == pytest.approx(
        measure_run(RunDir(trained), before_attempt=3)["wall_time_s"])
    assert main(["benchmark", str(exported), "--at-attempts", "2", *TINY,
                 "--out", str(tmp_path / "refused")]) != 0  # attempt 2 was not kept


def test_the_page_shows_the_curves_and_the_cost(curve_benchmark, tmp_path):
    page = tmp_path / "benchmark.md"
    assert main(["benchmark", "--report", str(curve_benchmark), "--markdown", str(page)]) == 0
    document = page.read_text(encoding="utf-8")
    assert "## Learning curves and the training cost" in document
    (curve,) = learning_curves(read_benchmark(curve_benchmark))
    assert [p.attempts_before for p in curve.points] == [0, 2, 3]
    shares = ", ".join(f"{n}: {100 * p.success.rate:.0f} %"
                       for n, p in zip((0, 2, 3), curve.points, strict=True))
    assert f"| {curve.label} | {shares} |" in document
    assert (tmp_path / "figures" / "benchmark-learning-curves.png").stat().st_size > 0


def test_an_attempt_without_a_table_is_refused(trained, tmp_path, capsys):
    assert main(["benchmark", str(trained), "--at-attempts", "9", *TINY,
                 "--out", str(tmp_path / "out")]) != 0
    assert "no table as attempt 9 began" in capsys.readouterr().err


def test_the_cost_is_the_first_point_that_reaches_the_rate():
    def point(attempt, successes):
        return CurvePoint(attempt, 100 * attempt, 60.0 * attempt, rate(successes, 20), 0.5)

    curve = LearningCurve("run", (point(1, 3), point(51, 19), point(101, 18), point(151, 20)))
    assert curve.reached().attempt == 51  # 95 %: the first at or above 90 %
    assert curve.reached(0.97).attempt == 151
    never = LearningCurve("run", (point(1, 3), point(51, 12), point(101, 12)))
    assert never.reached() is None and never.best().attempt == 51  # the earliest best

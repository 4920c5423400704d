"""``evofql evaluate RUN_DIR RUN_DIR ...``: many runs, on workers, resumed, pooled."""

import json
import shutil

import pytest

from evofql.cli import main
from evofql.experiments.evaluations import pool_evaluations
from evofql.learners.fql.presets import preset_config
from evofql.learners.fql.run import TrainingRun

EPISODES = ["--episodes", "2"]


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory):
    """Two finished runs (seeds 0 and 1) of two attempts of at most 2 s."""
    directory = tmp_path_factory.mktemp("runs")
    for seed in (0, 1):
        config = preset_config("tuned", num_attempts=2, time_limit_s=2.0, seed=seed)
        TrainingRun(config, directory / f"seed-{seed}").run()
    return directory / "seed-0", directory / "seed-1"


def _copies(runs, where):
    """Copies of ``runs`` in ``where``, without any evaluation."""
    copies = []
    for run in runs:
        copy = where / run.name
        shutil.copytree(run, copy, ignore=shutil.ignore_patterns("evaluation"))
        copies.append(copy)
    return copies


def _files(run):
    """The bytes of a run's evaluation files."""
    return {name: (run / "evaluation" / name).read_bytes()
            for name in ("episodes.csv", "evaluation.json")}


def test_several_runs_equal_each_evaluated_alone(two_runs, tmp_path, capsys):
    alone = {}
    for run in two_runs:
        out = tmp_path / "alone" / run.name
        assert main(["evaluate", str(run), *EPISODES, "--out", str(out)]) == 0
        alone[run.name] = out
    runs = _copies(two_runs, tmp_path / "together")
    capsys.readouterr()
    assert main(["evaluate", *map(str, runs), *EPISODES]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[-3].startswith(f"{runs[0]}: 2 greedy episodes on curve")
    assert lines[-2].startswith(f"{runs[1]}: 2 greedy episodes on curve")
    assert lines[-1].startswith("2 runs evaluated: success rate over runs mean")
    for run in runs:
        assert (run / "evaluation" / "episodes.csv").read_bytes() == (
            alone[run.name] / "episodes.csv").read_bytes()
        together = json.loads((run / "evaluation" / "evaluation.json").read_text())
        single = json.loads((alone[run.name] / "evaluation.json").read_text())
        assert together["run_dir"] == str(run)
        assert {**together, "run_dir": None} == {**single, "run_dir": None}


def test_two_workers_write_what_one_writes_and_a_rerun_resumes(two_runs, tmp_path, capsys):
    runs = _copies(two_runs, tmp_path)
    assert main(["evaluate", *map(str, runs), *EPISODES, "--workers", "1"]) == 0
    one = [_files(run) for run in runs]
    assert main(["evaluate", *map(str, runs), *EPISODES, "--workers", "2", "--force"]) == 0
    assert [_files(run) for run in runs] == one  # bit for bit
    # Evaluated before with the same settings: skipped, nothing rewritten.
    written = [(run / "evaluation" / "evaluation.json").stat().st_mtime_ns for run in runs]
    capsys.readouterr()
    assert main(["evaluate", *map(str, runs), *EPISODES, "--workers", "2"]) == 0
    out = capsys.readouterr().out
    assert out.count(": evaluated before: 2 greedy episodes") == 2
    assert [(run / "evaluation" / "evaluation.json").stat().st_mtime_ns
            for run in runs] == written
    # Other settings are another evaluation: made again.
    assert main(["evaluate", str(runs[0]), "--episodes", "1"]) == 0
    assert "1 greedy episodes" in capsys.readouterr().out
    assert json.loads((runs[0] / "evaluation" / "evaluation.json").read_text())[
        "num_episodes"] == 1


def test_an_unfinished_run_is_skipped_and_said_so(two_runs, tmp_path, capsys):
    finished, unfinished = _copies(two_runs, tmp_path)
    (unfinished / "finished.json").unlink()
    assert main(["evaluate", str(finished), str(unfinished), *EPISODES]) == 0
    out = capsys.readouterr().out
    assert f"{unfinished}: not finished (no finished.json): skipped" in out
    assert out.splitlines()[-1].endswith("; 1 not finished, skipped")
    assert out.splitlines()[-1].startswith("1 runs evaluated")
    assert (finished / "evaluation").is_dir() and not (unfinished / "evaluation").exists()


def test_out_takes_a_single_run_in_one_line(two_runs, tmp_path, capsys):
    assert main(["evaluate", *map(str, two_runs), "--out", str(tmp_path / "e")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--out takes a single RUN_DIR, got 2" in err
    assert not (tmp_path / "e").exists()


def test_pooling_counts_the_runs_reaching_the_criterion():
    documents = [{"success_rate": rate, "spl": rate / 2} for rate in (1.0, 0.8, 0.75, 0.0)]
    pooled = pool_evaluations(documents)
    assert (pooled.num_runs, pooled.num_reaching) == (4, 2)
    assert pooled.mean_success_rate == pytest.approx(0.6375)
    assert pooled.median_success_rate == pytest.approx(0.775)
    assert (pooled.min_success_rate, pooled.max_success_rate) == (0.0, 1.0)
    assert pooled.mean_spl == pytest.approx(0.31875)


def test_a_run_that_fails_is_reported_and_the_others_go_on(two_runs, tmp_path, capsys):
    good, bad = _copies(two_runs, tmp_path)
    (bad / "qtable.json").write_text('{"format": "evofql-qtable", "q": [[1, 2]]}')
    assert main(["evaluate", str(good), str(bad), *EPISODES, "--workers", "2"]) == 1
    captured = capsys.readouterr()
    assert f"{bad}: failed: CheckpointError: " in captured.err and "shape (1, 2)" in captured.err
    assert captured.out.splitlines()[-1].endswith("; 1 failed")
    assert (good / "evaluation" / "evaluation.json").exists()
    assert not (bad / "evaluation").exists()


def test_the_disc_rule_replaces_the_scenarios_and_is_an_evaluation_setting(two_runs, tmp_path,
                                                                           capsys):
    from evofql.experiments.evaluations import EvaluationOptions
    from evofql.world.scenario import load_scenario
    maze = load_scenario("maze")
    assert maze.success_rule == "fraction"
    disc = EvaluationOptions(success_rule="disc")
    assert disc.scenario(maze).success_rule == "disc"
    assert disc.scenario(maze).goal_radius_m() == maze.target.radius
    assert EvaluationOptions().scenario(maze).success_rule == "fraction"
    with pytest.raises(ValueError, match="'disc'"):
        EvaluationOptions(success_rule="fraction")
    [run] = _copies(two_runs[:1], tmp_path)
    assert main(["evaluate", str(run), *EPISODES]) == 0
    scenario_rule = (run / "evaluation" / "evaluation.json").read_text()
    assert json.loads(scenario_rule)["success"] == "scenario"
    assert main(["evaluate", str(run), *EPISODES, "--success", "disc"]) == 0
    assert "evaluated before" not in capsys.readouterr().out  # another setting: evaluated
    disc_rule = json.loads((run / "evaluation-disc" / "evaluation.json").read_text())
    assert disc_rule["success"] == "disc"
    assert (run / "evaluation" / "evaluation.json").read_text() == scenario_rule  # kept
    assert main(["evaluate", str(run), *EPISODES, "--success", "disc"]) == 0
    assert "evaluated before" in capsys.readouterr().out


def test_online_learning_is_a_setting_of_its_own_folder_and_refused_for_a_baseline(
        two_runs, tmp_path, capsys):
    from evofql.experiments.evaluations import EvaluationOptions
    with pytest.raises(ValueError, match="learning must be one of"):
        EvaluationOptions(learning="continued")
    [run] = _copies(two_runs[:1], tmp_path)
    assert main(["evaluate", str(run), *EPISODES]) == 0
    frozen = (run / "evaluation" / "evaluation.json").read_text()
    assert json.loads(frozen)["learning"] == "frozen"
    assert main(["evaluate", str(run), *EPISODES, "--learning", "online"]) == 0
    printed = capsys.readouterr().out
    assert "evaluated before" not in printed and "2 greedy, learning episodes" in printed
    online = json.loads((run / "evaluation-online" / "evaluation.json").read_text())
    assert online["learning"] == "online" and online["policy"] == "fql-greedy-online"
    assert (run / "evaluation" / "evaluation.json").read_text() == frozen  # kept
    assert main(["evaluate", str(run), *EPISODES, "--learning", "online"]) == 0
    assert "evaluated before" in capsys.readouterr().out
    assert main(["evaluate", str(run), *EPISODES, "--learning", "online",
                 "--success", "disc"]) == 0
    assert (run / "evaluation-online-disc" / "evaluation.json").is_file()
    assert main(["evaluate", "--policy", "forward", "--scenario", "curve", *EPISODES,
                 "--learning", "online", "--out", str(tmp_path / "b")]) == 2
    assert "a baseline does not learn" in capsys.readouterr().err

"""``evofql evaluate RUN_DIR --scenario S``: a trained run's frozen table in another scenario,
into its own folder, resumed like any evaluation."""

import csv
import json
import math

import pytest

from evofql.cli import main
from evofql.learners.fql.presets import preset_config
from evofql.learners.fql.run import TrainingRun
from evofql.world.scenario import load_scenario


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """A finished run of one attempt of at most 2 s in ``curve``."""
    directory = tmp_path_factory.mktemp("run") / "train"
    TrainingRun(preset_config("tuned", num_attempts=1, time_limit_s=2.0), directory).run()
    return directory


def test_a_run_is_evaluated_in_the_scenario_given_into_its_own_folder(run, capsys):
    assert main(["evaluate", str(run), "--scenario", "s-curve", "--episodes", "1"]) == 0
    assert "1 greedy episodes on s-curve" in capsys.readouterr().out
    document = json.loads((run / "evaluation-s-curve" / "evaluation.json").read_text())
    assert (document["scenario"], document["trained_scenario"]) == ("s-curve", "curve")
    assert document["policy"] == "fql-greedy"
    with open(run / "evaluation-s-curve" / "episodes.csv", newline="") as file:
        (episode,) = csv.DictReader(file)
    start = load_scenario("s-curve").start
    assert math.dist((float(episode["start_x"]), float(episode["start_y"])),
                     (start.x, start.y)) <= 0.1 + 1e-9  # s-curve's start, jittered
    assert float(episode["sim_time_s"]) <= 2.0  # the run's own time limit
    # The same again is skipped; the run's own scenario is another evaluation, elsewhere.
    assert main(["evaluate", str(run), "--scenario", "s-curve", "--episodes", "1"]) == 0
    assert "evaluated before" in capsys.readouterr().out
    assert main(["evaluate", str(run), "--episodes", "1"]) == 0
    own = json.loads((run / "evaluation" / "evaluation.json").read_text())
    assert own["scenario"] == "curve" and "trained_scenario" not in own
    assert main(["evaluate", str(run), "--scenario", "s-curve", "--episodes", "1",
                 "--success", "disc"]) == 0
    assert (run / "evaluation-s-curve-disc" / "evaluation.json").is_file()


def test_an_evaluation_elsewhere_is_not_one_in_the_runs_own_scenario(run, tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["evaluate", str(run), "--episodes", "1", "--out", str(out)]) == 0
    capsys.readouterr()
    assert main(["evaluate", str(run), "--scenario", "curve", "--episodes", "1",
                 "--out", str(out)]) == 0
    assert "evaluated before" not in capsys.readouterr().out
    assert json.loads((out / "evaluation.json").read_text())["trained_scenario"] == "curve"


def test_a_scenario_whose_folder_is_another_evaluations_needs_out(run, tmp_path, capsys):
    disc = tmp_path / "disc.yaml"
    disc.write_text("start: {x: 0, y: 0}\ntarget: {x: 2, y: 0}\n"
                    "walls:\n  - {from: [-1, 1], to: [3, 1]}\n")
    assert main(["evaluate", str(run), "--scenario", str(disc), "--episodes", "1"]) == 2
    assert "its folder evaluation-disc is that of another evaluation" in capsys.readouterr().err
    assert not (run / "evaluation-disc").exists()

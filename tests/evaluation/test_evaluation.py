"""Greedy evaluation of a trained run, from jittered starts, through the CLI."""

import csv
import dataclasses
import json

import pytest

from evofql.cli import main
from evofql.environment.navigation_env import NavigationEnv
from evofql.evaluation.episodes import DEFAULT_JITTER, evaluation_scenario
from evofql.learners.fql.presets import preset_config
from evofql.learners.fql.run import TrainingRun
from evofql.world.scenario import StartJitter, load_scenario


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    directory = tmp_path_factory.mktemp("trained")
    TrainingRun(preset_config("tuned", num_attempts=2, time_limit_s=2.0), directory).run()
    return directory


def _episodes(path):
    with open(path, newline="") as file:
        return list(csv.DictReader(file))


def test_evaluate_writes_episodes_and_a_summary(trained, tmp_path, capsys):
    out = tmp_path / "eval"
    assert main(["evaluate", str(trained), "--episodes", "3", "--out", str(out)]) == 0
    assert "3 greedy episodes" in capsys.readouterr().out
    rows = _episodes(out / "episodes.csv")
    assert [r["episode"] for r in rows] == ["1", "2", "3"]
    starts = {(r["start_x"], r["start_y"], r["start_yaw"]) for r in rows}
    assert len(starts) == 3  # jittered: every episode starts elsewhere
    summary = json.loads((out / "evaluation.json").read_text())
    assert summary["num_episodes"] == 3 and summary["policy"] == "fql-greedy"
    rates = summary["success_rate"] + summary["collision_rate"] + summary["timeout_rate"]
    assert rates == pytest.approx(1.0)
    assert summary["jitter_xy_m"] == DEFAULT_JITTER.xy_m
    # The same seed gives the same episodes; no jitter gives one start thrice.
    again = tmp_path / "again"
    assert main(["evaluate", str(trained), "--episodes", "3", "--out", str(again)]) == 0
    assert (again / "episodes.csv").read_bytes() == (out / "episodes.csv").read_bytes()
    still = tmp_path / "still"
    assert main(["evaluate", str(trained), "--episodes", "2", "--jitter-xy", "0",
                 "--jitter-yaw", "0", "--out", str(still)]) == 0
    rows = _episodes(still / "episodes.csv")
    assert rows[0]["start_x"] == rows[1]["start_x"] and rows[0]["outcome"] == rows[1]["outcome"]


def test_evaluate_refuses_a_directory_without_a_run(tmp_path, capsys):
    assert main(["evaluate", str(tmp_path)]) == 2
    assert "no config.json" in capsys.readouterr().err


def test_the_scenario_s_own_jitter_wins_over_the_default():
    scenario = dataclasses.replace(load_scenario("curve"), jitter=StartJitter(0.2, 5.0))
    assert evaluation_scenario(scenario).jitter == StartJitter(0.2, 5.0)
    assert evaluation_scenario(load_scenario("curve")).jitter == DEFAULT_JITTER


def test_env_reset_seed_decides_a_jittered_start():
    scenario = dataclasses.replace(load_scenario("curve"), jitter=StartJitter(0.1, 10.0))
    env = NavigationEnv(scenario)
    try:
        starts = [env.reset(seed=s)[1] for s in (1, 2, 1)]
    finally:
        env.close()
    assert (starts[0]["x"], starts[0]["yaw"]) == (starts[2]["x"], starts[2]["yaw"])
    assert (starts[0]["x"], starts[0]["yaw"]) != (starts[1]["x"], starts[1]["yaw"])
    nominal = scenario.start
    for info in starts:
        assert ((info["x"] - nominal.x) ** 2 + (info["y"] - nominal.y) ** 2) ** 0.5 <= 0.1 + 1e-6


def test_the_evaluation_s_settings_come_from_a_file_and_by_key_under_the_flags(tmp_path,
                                                                              capsys):
    from evofql.cli import main

    config = tmp_path / "evaluation.yaml"
    config.write_text("num_episodes: 3\nseed: 5\njitter_xy_m: 0.0\n")
    out = tmp_path / "forward"
    assert main(["evaluate", "--policy", "forward", "--scenario", "curve", "--config",
                 str(config), "--set", "num_episodes=2", "--seed", "7", "--out", str(out)]) == 0
    document = json.loads((out / "evaluation.json").read_text())
    assert (document["num_episodes"], document["seed"], document["jitter_xy_m"]) == (2, 7, 0.0)
    assert main(["evaluate", "--policy", "forward", "--scenario", "curve", "--set",
                 "in_scenario=maze"]) == 2
    assert "unknown evaluation setting in_scenario" in capsys.readouterr().err

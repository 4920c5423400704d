"""Training runs: reproducible, resumable bit for bit, and careful with the files they own."""

import csv
import dataclasses
import io
import json

import numpy as np
import pytest

from evofql.cli import main
from evofql.environment.rollout import Callback
from evofql.learners.fql.config import TrainConfig
from evofql.learners.fql.presets import preset_config
from evofql.learners.fql.run import TrainingRun
from evofql.training.files import CheckpointError, load_qtable, save_qtable
from evofql.training.run_dir import RunDir
from run_files import run_files


def tiny_config(**overrides):
    """Four 2.5 s attempts in the curve; evolution breeds after one attempt without progress."""
    config = preset_config("tuned", scenario="curve", num_attempts=4, seed=7, time_limit_s=2.5)
    config = dataclasses.replace(config, evolution=dataclasses.replace(config.evolution,
                                                                       patience=1))
    return dataclasses.replace(config, **overrides)


@pytest.fixture(scope="module")
def finished_run(tmp_path_factory):
    directory = tmp_path_factory.mktemp("finished")
    summary = TrainingRun(tiny_config(), directory).run()
    return directory, summary


def test_a_run_writes_its_results(finished_run):
    directory, summary = finished_run
    files = run_files(directory)
    for name in ("config.json", "attempts.csv", "evolution.csv", "qtable.json", "summary.json",
                 "checkpoint.json", "finished.json", "trajectories/attempt-0001.csv",
                 "trajectories/attempt-0004.csv"):
        assert name in files
    lines = files["attempts.csv"].decode().splitlines()
    assert lines[0].split(",")[:3] == ["attempt", "outcome", "num_steps"]
    assert len(lines) == 1 + 4 and summary.num_attempts == 4
    assert json.loads(files["config.json"])["preset"] == "tuned"
    # 2.5 s at 0.1 s a step: at most 25 steps an attempt.
    steps = [int(line.split(",")[2]) for line in lines[1:]]
    assert all(1 <= s <= 25 for s in steps)
    assert summary.num_children_bred >= 1  # patience 1 over four attempts without success
    saved = json.loads(files["summary.json"])
    assert saved["num_attempts"] == 4 and saved["spl"] == summary.spl
    assert 5.66 < saved["shortest_path_m"] < 7.2  # around the curve, longer than the chord
    rows = list(csv.DictReader(io.StringIO(files["attempts.csv"].decode())))
    assert any(row["evolved"] == "1" for row in rows)


def test_same_seed_same_results_bit_for_bit(finished_run, tmp_path):
    directory, _ = finished_run
    TrainingRun(tiny_config(), tmp_path).run()
    assert run_files(tmp_path) == run_files(directory)


def test_another_seed_explores_differently(finished_run, tmp_path):
    directory, _ = finished_run
    TrainingRun(tiny_config(seed=8), tmp_path).run()
    assert run_files(tmp_path)["attempts.csv"] != run_files(directory)["attempts.csv"]


class Stop(KeyboardInterrupt):
    pass


def test_resume_after_a_stop_between_attempts(finished_run, tmp_path):
    directory, _ = finished_run

    class StopAfterTwo(Callback):
        def on_attempt_end(self, result):
            if result.attempt == 2:
                raise Stop

    with pytest.raises(Stop):
        TrainingRun(tiny_config(), tmp_path).run([StopAfterTwo()])
    assert len(run_files(tmp_path)["attempts.csv"].decode().splitlines()) == 1 + 2
    TrainingRun(tiny_config(), tmp_path, resume=True).run()
    assert run_files(tmp_path) == run_files(directory)


def test_resume_after_a_stop_in_the_middle_of_an_attempt(finished_run, tmp_path, monkeypatch):
    directory, _ = finished_run
    run = TrainingRun(tiny_config(), tmp_path)
    calls = {"n": 0}
    learn = run.agent.controller.learn

    def learn_then_stop(*args, **kwargs):
        calls["n"] += 1
        if calls["n"] == 40:  # inside the second attempt
            raise Stop
        return learn(*args, **kwargs)

    monkeypatch.setattr(run.agent.controller, "learn", learn_then_stop)
    with pytest.raises(Stop):
        run.run()
    TrainingRun(tiny_config(), tmp_path, resume=True).run()
    assert run_files(tmp_path) == run_files(directory)


def test_a_directory_with_a_run_is_never_overwritten(finished_run):
    directory, _ = finished_run
    before = run_files(directory)
    with pytest.raises(FileExistsError, match="already holds a training run"):
        TrainingRun(tiny_config(), directory)
    with pytest.raises(CheckpointError, match=r"other settings \(seed differ"):
        TrainingRun(tiny_config(seed=99), directory, resume=True)
    assert run_files(directory) == before


@pytest.mark.parametrize(("text", "message"), [
    ("{not json", "damaged checkpoint"),
    ('{"format": "something-else"}', "not an evofql checkpoint"),
    ('{"format": "evofql-checkpoint", "version": 2, "config": {}}', "missing controller"),
    ('{"format": "evofql-checkpoint", "version": 99}', "checkpoint version 99"),
])
def test_a_bad_checkpoint_is_refused_and_left_alone(tmp_path, text, message):
    TrainingRun(tiny_config(num_attempts=1), tmp_path).run()
    checkpoint = tmp_path / "checkpoint.json"
    checkpoint.write_text(text)
    with pytest.raises(CheckpointError, match=message):
        TrainingRun(tiny_config(num_attempts=1), tmp_path, resume=True)
    assert checkpoint.read_text() == text


def test_qtable_round_trip_and_refusals(tmp_path):
    q = np.random.default_rng(0).normal(size=(8, 4))
    path = tmp_path / "q.json"
    save_qtable(path, q)
    document = json.loads(path.read_text())
    assert document["rules"][:2] == ["TTT", "TTD"] and document["rules"][-1] == "DDD"
    assert np.array_equal(load_qtable(path, num_rules=8, num_actions=4), q)
    with pytest.raises(CheckpointError, match=r"shape \(8, 4\).*\(32, 4\)"):
        load_qtable(path, num_rules=32, num_actions=4)
    path.write_text('{"format": "evofql-checkpoint"}')
    with pytest.raises(CheckpointError, match="not an evofql Q-table"):
        load_qtable(path, num_rules=8, num_actions=4)


def test_transfer_starts_from_the_given_qtable(finished_run, tmp_path):
    directory, _ = finished_run
    config = tiny_config(init_qtable=str(directory / "qtable.json"), scenario="s-curve")
    run = TrainingRun(config, tmp_path)
    expected = load_qtable(directory / "qtable.json", num_rules=8, num_actions=4)
    assert np.array_equal(run.agent.q, expected)


def test_config_round_trips_through_json():
    config = tiny_config()
    assert TrainConfig.from_dict(json.loads(config.to_json())) == config
    assert preset_config("paper").r1.d_max_cap is None
    assert preset_config("tuned").r1.d_max_cap == 1.0


def test_train_command_end_to_end(tmp_path, capsys):
    out = tmp_path / "run"
    argv = ["train", "--scenario", "curve", "--reward", "r0", "--no-evo", "--seed", "1",
            "--attempts", "2", "--time-limit", "2", "--out", str(out), "--quiet"]
    assert main(argv) == 0
    printed = capsys.readouterr().out
    assert "2 attempts" in printed and "learning-curve.png" in printed
    assert (out / "trajectories.png").stat().st_size > 10_000
    assert (out / "learning-curve.png").stat().st_size > 10_000
    config = json.loads((out / "config.json").read_text())
    assert config["reward"] == "r0" and config["evolution"]["enabled"] is False
    # Again without --resume: refused, in one line, with the way out.
    assert main(argv) == 2
    assert "--resume" in capsys.readouterr().err
    # Resuming a finished run does nothing more and succeeds.
    assert main([*argv, "--resume"]) == 0
    (out / "checkpoint.json").write_text("garbage")
    assert main([*argv, "--resume"]) == 2
    assert "damaged checkpoint" in capsys.readouterr().err


def test_a_run_is_finished_only_once_its_marker_is_written(finished_run, tmp_path):
    directory, _ = finished_run
    run_dir = RunDir(directory)
    assert run_dir.is_finished() and run_dir.is_finished(tiny_config().to_dict())
    assert not run_dir.is_finished(tiny_config(seed=99).to_dict())

    class StopAfterLast(Callback):
        def on_attempt_end(self, result):
            if result.attempt == 4:
                raise Stop

    with pytest.raises(Stop):  # every attempt's files written, the marker not yet
        TrainingRun(tiny_config(), tmp_path).run([StopAfterLast()])
    assert len(RunDir(tmp_path).read_attempts()) == 4 and not RunDir(tmp_path).is_finished()
    TrainingRun(tiny_config(), tmp_path, resume=True).run()
    assert RunDir(tmp_path).is_finished()


def test_resume_without_a_checkpoint_starts_afresh_and_says_so(finished_run, tmp_path, capsys):
    directory, _ = finished_run
    TrainingRun(tiny_config(), tmp_path, resume=True).run()
    assert "starting the run afresh" in capsys.readouterr().err
    assert run_files(tmp_path) == run_files(directory)


def test_config_records_provenance_and_resume_ignores_it(finished_run):
    directory, _ = finished_run
    document = json.loads((directory / "config.json").read_text())
    provenance = document["provenance"]
    assert provenance["evofql"] and provenance["mujoco"] and provenance["numpy"]
    assert RunDir(directory).read_settings() == json.loads(json.dumps(tiny_config().to_dict()))


def test_perception_flags_reach_the_config():
    from evofql.cli import build_parser
    from evofql.commands.train import config_from_args

    args = build_parser().parse_args(["train", "--out", "x", "--flow", "classic",
                                      "--densities", "translational", "--ego-motion",
                                      "commanded", "--regions", "5"])
    perception = config_from_args(args).perception
    assert (perception.flow_method, perception.densities, perception.ego_motion,
            perception.num_regions) == ("classic", "translational", "commanded", 5)
    default = config_from_args(build_parser().parse_args(["train", "--out", "x"])).perception
    assert default.flow_method == "ego" and default.densities == "total"


def test_a_refused_directory_releases_the_simulator(finished_run, monkeypatch, capsys):
    """`train` into a directory that holds a run exits 2 and closes the backend it opened
    (a CoppeliaSim connection would otherwise stay open)."""
    import evofql.sim.factory as factory

    directory, _ = finished_run
    opened = []
    real = factory.make_backend

    def tracked(*args, **kwargs):
        backend = real(*args, **kwargs)
        close = backend.close
        backend.close = lambda: (opened.append("closed"), close())
        return backend

    monkeypatch.setattr(factory, "make_backend", tracked)
    assert main(["train", "--out", str(directory), "--attempts", "4", "--quiet"]) == 2
    assert "already holds a training run" in capsys.readouterr().err
    assert opened == ["closed"]

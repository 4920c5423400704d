"""PPO through the project's loop: it learns as it drives, writes a run directory that
``evofql evaluate`` reads, and is reproducible bit for bit."""

import dataclasses
import io
import json
import shutil
import zipfile

import numpy as np
import pytest

pytest.importorskip("stable_baselines3", reason="PPO needs the optional extra: "
                    "pip install 'evofql[rl]' (stable-baselines3, torch)")

import torch

from evofql.cli import main
from evofql.environment.rollout import rollout
from evofql.environment.settings import EnvSettings, make_env
from evofql.learners.fql.presets import preset_config
from evofql.learners.ppo.agent import PPOAgent
from evofql.learners.ppo.config import PPOConfig, PPOSettings
from evofql.learners.ppo.run import PPOTrainingRun
from evofql.training.files import CheckpointError
from evofql.training.run_dir import RunDir
from run_callbacks import Rewards, StopAfter

TINY_PPO = PPOSettings(n_steps=16, batch_size=8, n_epochs=2)


def tiny_config(observation="features", *, seed=5, time_limit_s=2.5, num_attempts=3):
    """Short attempts in the curve (at most 25 steps each), an update every 16 steps."""
    environment = preset_config("tuned", scenario="curve", seed=seed,
                                num_attempts=num_attempts, time_limit_s=time_limit_s)
    return PPOConfig.from_train_config(environment, observation=observation, ppo=TINY_PPO)


def parameters(agent):
    return torch.cat([p.detach().flatten().clone() for p in agent.model.policy.parameters()])


def test_ppo_updates_every_n_steps_within_the_rollout_loop():
    config = tiny_config()
    agent = PPOAgent(config)
    before = parameters(agent)
    env = make_env(EnvSettings.of(config))
    results = rollout(env, agent, num_attempts=3, seed=config.seed)
    env.close()
    num_steps = sum(r.num_steps for r in results)
    assert num_steps > 16
    assert agent.num_updates == num_steps // 16
    assert agent.buffer.pos == num_steps % 16
    assert agent.model.num_timesteps == num_steps
    assert not torch.equal(before, parameters(agent))


def test_a_step_cut_by_the_time_limit_is_bootstrapped_by_gamma_times_its_value():
    config = tiny_config(time_limit_s=0.3)  # three 0.1 s steps, then the time limit
    config = dataclasses.replace(config, ppo=dataclasses.replace(config.ppo, reward_scale=1e5))
    agent = PPOAgent(config)
    env = make_env(EnvSettings.of(config))
    rewards = Rewards()
    results = rollout(env, agent, num_attempts=1, seed=config.seed, callbacks=[rewards])
    env.close()
    assert results[0].outcome == "timeout" and results[0].num_steps == 3
    stored = agent.buffer.rewards[:3, 0]
    # PPO learns from reward x 1e5 (the rows of the run keep R1's own values).
    np.testing.assert_allclose(stored[:2], np.multiply(rewards.rewards[:2], 1e5), rtol=1e-6)
    # No update yet, so the value network is the one the step was stored with.
    expected = rewards.rewards[2] * 1e5 + 0.99 * agent.value(agent._obs)
    assert stored[2] == pytest.approx(expected, rel=1e-5)
    assert list(agent.buffer.episode_starts[:3]) == [1.0, 0.0, 0.0]


@pytest.fixture(scope="module")
def finished_ppo_run(tmp_path_factory):
    directory = tmp_path_factory.mktemp("ppo-run")
    summary = PPOTrainingRun(tiny_config(), directory).run()
    return directory, summary


def test_a_ppo_run_writes_the_files_of_a_run(finished_ppo_run):
    directory, summary = finished_ppo_run
    run_dir = RunDir(directory)
    assert run_dir.is_finished()
    settings = run_dir.read_settings()
    assert settings["learner"] == "ppo" and settings["ppo"]["n_steps"] == 16
    assert PPOConfig.from_dict(settings) == tiny_config()
    assert "stable-baselines3" in run_dir.read_provenance()
    rows = run_dir.read_attempts()
    assert [int(r["attempt"]) for r in rows] == [1, 2, 3] and summary.num_attempts == 3
    assert len(run_dir.read_trajectory(3)) == int(rows[2]["num_steps"])
    assert run_dir.read_trajectory(1)[0]["densities"].count(" ") == 2  # 3 regions
    assert json.loads(run_dir.file(RunDir.SUMMARY).read_text())["num_children_bred"] == 0
    assert run_dir.file(RunDir.PPO_MODEL).stat().st_size > 0


def test_evaluate_drives_a_ppo_run_s_model_greedily(finished_ppo_run, tmp_path):
    directory, _ = finished_ppo_run
    assert main(["evaluate", str(directory), "--episodes", "2", "--out", str(tmp_path)]) == 0
    evaluation = json.loads((tmp_path / "evaluation.json").read_text())
    assert evaluation["policy"] == "ppo-features-greedy"
    assert evaluation["num_episodes"] == 2
    assert len((tmp_path / "episodes.csv").read_text().splitlines()) == 1 + 2


def test_an_exported_ppo_run_keeps_its_model_and_drives_as_the_run(finished_ppo_run,
                                                                   tmp_path):
    """``evofql export`` keeps ``ppo-model.zip`` (not the checkpoint): the export is driven
    as the run is, e.g. by a benchmark made on another machine."""
    directory, _ = finished_ppo_run
    runs = tmp_path / "runs" / "attempts-3" / "ppo-features" / "curve" / "seed-00"
    shutil.copytree(directory, runs)
    assert main(["export", str(tmp_path / "runs"), str(tmp_path / "results")]) == 0
    exported = tmp_path / "results" / runs.relative_to(tmp_path / "runs")
    assert (exported / RunDir.PPO_MODEL).read_bytes() == (
        directory / RunDir.PPO_MODEL).read_bytes()
    assert not (exported / "ppo-checkpoint.zip").exists()
    for run, out in ((directory, "own"), (exported, "exported")):
        assert main(["evaluate", str(run), "--episodes", "2", "--out",
                     str(tmp_path / out)]) == 0
    assert ((tmp_path / "own" / "episodes.csv").read_text()
            == (tmp_path / "exported" / "episodes.csv").read_text())


def test_a_ppo_run_is_reproducible_bit_for_bit(finished_ppo_run, tmp_path):
    directory, _ = finished_ppo_run
    PPOTrainingRun(tiny_config(), tmp_path / "again").run()
    PPOTrainingRun(tiny_config(seed=6), tmp_path / "other").run()
    for name in ("attempts.csv", "trajectories/attempt-0003.csv"):
        assert (tmp_path / "again" / name).read_bytes() == (directory / name).read_bytes()
    other = (tmp_path / "other" / "trajectories/attempt-0003.csv").read_bytes()
    assert other != (directory / "trajectories/attempt-0003.csv").read_bytes()


def test_a_ppo_run_refuses_a_directory_that_holds_a_run(finished_ppo_run):
    directory, _ = finished_ppo_run
    with pytest.raises(FileExistsError, match="continue it with --resume"):
        PPOTrainingRun(tiny_config(), directory)


def model_parameters(directory):
    return parameters(PPOAgent(tiny_config(), greedy=True,
                               model=RunDir(directory).load_ppo_model()))


@pytest.mark.parametrize("stop_after", [1, 2])
def test_a_resumed_ppo_run_ends_as_one_that_never_stopped(finished_ppo_run, tmp_path,
                                                          stop_after):
    directory, summary = finished_ppo_run
    with pytest.raises(KeyboardInterrupt):
        PPOTrainingRun(tiny_config(), tmp_path).run([StopAfter(stop_after)])
    stopped = PPOTrainingRun(tiny_config(), tmp_path, resume=True)
    # Attempts of at most 25 steps and an update every 16: the buffer is part-filled at the
    # stop, so what is resumed is PPO's state within an update, not only the model.
    assert stopped.num_attempts_done == stop_after and 0 < stopped.agent.buffer.pos < 16
    assert stopped.run() == summary
    names = ["attempts.csv", *(f"trajectories/attempt-{k:04d}.csv" for k in (1, 2, 3))]
    for name in names:
        assert (tmp_path / name).read_bytes() == (directory / name).read_bytes(), name
    assert torch.equal(model_parameters(tmp_path), model_parameters(directory))
    assert RunDir(tmp_path).is_finished()


def test_a_version_1_ppo_checkpoint_resumes_bit_for_bit(finished_ppo_run, tmp_path):
    """A run stopped under version 1 (the rows of attempts.csv in the checkpoint) resumes to
    the files of a run never stopped."""
    directory, summary = finished_ppo_run
    with pytest.raises(KeyboardInterrupt):
        PPOTrainingRun(tiny_config(), tmp_path).run([StopAfter(2)])
    checkpoint = tmp_path / "ppo-checkpoint.zip"
    with zipfile.ZipFile(checkpoint) as archive:
        members = {name: archive.read(name) for name in archive.namelist()}
    state = json.loads(members["checkpoint.json"])
    rows = RunDir(tmp_path).read_attempt_rows()
    del state["attempts_done"], state["appended"]
    members["checkpoint.json"] = json.dumps({**state, "version": 1, "rows": rows}).encode()
    with zipfile.ZipFile(checkpoint, "w") as archive:
        for name, content in members.items():
            archive.writestr(name, content)
    (tmp_path / "attempts.csv").write_text("damaged past the checkpoint's rows")
    assert PPOTrainingRun(tiny_config(), tmp_path, resume=True).run() == summary
    names = ["attempts.csv", *(f"trajectories/attempt-{k:04d}.csv" for k in (1, 2, 3))]
    for name in names:
        assert (tmp_path / name).read_bytes() == (directory / name).read_bytes(), name
    assert torch.equal(model_parameters(tmp_path), model_parameters(directory))


def test_a_resumed_image_run_goes_on_from_the_frames_it_saved_as_bytes(tmp_path):
    config = tiny_config("image", num_attempts=2)
    PPOTrainingRun(config, tmp_path / "straight").run()
    with pytest.raises(KeyboardInterrupt):
        PPOTrainingRun(config, tmp_path / "stopped").run([StopAfter(1)])
    with zipfile.ZipFile(tmp_path / "stopped" / "ppo-checkpoint.zip") as archive:
        arrays = np.load(io.BytesIO(archive.read("arrays.npz")))
    assert arrays["buffer.observations"].dtype == np.uint8
    resumed = PPOTrainingRun(config, tmp_path / "stopped", resume=True)
    assert 0 < resumed.agent.buffer.pos < 16
    resumed.run()
    for name in ("attempts.csv", "trajectories/attempt-0002.csv"):
        assert (tmp_path / "stopped" / name).read_bytes() == \
            (tmp_path / "straight" / name).read_bytes()
    models = [PPOAgent(config, greedy=True, model=RunDir(tmp_path / d).load_ppo_model())
              for d in ("straight", "stopped")]
    assert torch.equal(*map(parameters, models))


def test_a_ppo_checkpoint_holds_what_the_agent_goes_on_from(finished_ppo_run):
    directory, _ = finished_ppo_run
    training = PPOTrainingRun(tiny_config(), directory, resume=True)
    rows = RunDir(directory).read_attempts()
    assert training.num_attempts_done == 3 and training.agent.greedy is False
    assert training.agent.model.num_timesteps == sum(int(r["num_steps"]) for r in rows)
    assert training.agent.num_updates == training.agent.model.num_timesteps // 16
    assert training.agent.buffer.pos == training.agent.model.num_timesteps % 16
    assert torch.equal(parameters(training.agent), model_parameters(directory))


def test_a_ppo_run_resumed_with_other_settings_is_refused(finished_ppo_run):
    directory, _ = finished_ppo_run
    with pytest.raises(CheckpointError, match=r"other settings .*seed"):
        PPOTrainingRun(tiny_config(seed=6), directory, resume=True)


def test_a_damaged_ppo_checkpoint_is_refused_with_its_name(finished_ppo_run, tmp_path):
    directory, _ = finished_ppo_run
    for name in ("config.json", "ppo-checkpoint.zip"):
        (tmp_path / name).write_bytes((directory / name).read_bytes())
    checkpoint = tmp_path / "ppo-checkpoint.zip"
    checkpoint.write_bytes(checkpoint.read_bytes()[:1000])
    with pytest.raises(CheckpointError, match=r"ppo-checkpoint\.zip: not a readable PPO"):
        PPOTrainingRun(tiny_config(), tmp_path, resume=True)
    with zipfile.ZipFile(directory / "ppo-checkpoint.zip") as archive:
        state = json.loads(archive.read("checkpoint.json"))
        members = {name: archive.read(name) for name in archive.namelist()}
    state["attempts_done"] = 99
    with zipfile.ZipFile(checkpoint, "w") as archive:
        for name, content in members.items():
            archive.writestr(name, json.dumps(state) if name == "checkpoint.json" else content)
    with pytest.raises(CheckpointError,
                       match=r"attempts_done: expected an integer from 0 to \d+, got 99"):
        PPOTrainingRun(tiny_config(), tmp_path, resume=True)


def test_resume_without_a_ppo_checkpoint_starts_afresh(tmp_path, capsys):
    PPOTrainingRun(tiny_config(num_attempts=1), tmp_path, resume=True).run()
    assert "starting the run afresh" in capsys.readouterr().err
    assert RunDir(tmp_path).is_finished()


def test_the_image_observation_trains_a_cnn_on_the_downsampled_frame():
    config = tiny_config("image", num_attempts=1)
    agent = PPOAgent(config)
    assert agent.model.observation_space.shape == (1, 64, 64)
    assert type(agent.model.policy.features_extractor).__name__ == "NatureCNN"
    env = make_env(EnvSettings.of(config))
    results = rollout(env, agent, num_attempts=1, seed=config.seed)
    env.close()
    assert agent.num_updates == results[0].num_steps // 16 >= 1
    assert agent.buffer.observations.shape[1:] == (1, 1, 64, 64)


def test_the_goal_observation_adds_the_target_s_bearing_and_distance(tmp_path):
    from evofql.environment.features import goal_feature_vector

    assert np.allclose(goal_feature_vector(0.0, 5.0), [0.5, 1.0, 0.5])  # ahead, 5 m
    assert np.allclose(goal_feature_vector(np.pi / 2, 20.0), [1.0, 0.5, 1.0])  # left, far
    config = tiny_config("features-goal", num_attempts=2)
    agent = PPOAgent(config)
    env = make_env(EnvSettings.of(config))
    observation, info = env.reset(seed=1)
    encoded = agent.encoder.start(observation, info)
    assert encoded.shape == (10,) and agent.encoder.space.contains(encoded)
    assert np.allclose(encoded[7:], goal_feature_vector(info["target_bearing"],
                                                        info["target_distance"]))
    env.close()
    summary = PPOTrainingRun(config, tmp_path / "run").run()
    assert summary.num_attempts == 2


def test_with_sonar_sets_the_features_hold_the_groups_near_memberships_too():
    from evofql.environment.features import goal_feature_vector
    from evofql.perception.pipeline import PerceptionSettings
    from evofql.perception.sonar_sets import near_memberships

    config = tiny_config("features-goal", num_attempts=1)
    config = dataclasses.replace(config, perception=PerceptionSettings(sonar_sets=3))
    agent = PPOAgent(config)
    env = make_env(EnvSettings.of(config))
    observation, info = env.reset(seed=1)
    observation = {**observation, "sonar": np.full(16, 999.0)}
    observation["sonar"][[1, 4]] = 0.55, 0.2  # left halfway near, ahead fully near
    encoded = agent.encoder.start(observation, info)
    env.close()
    # 3 densities, 4 central sonars, then left / ahead / right near, then the goal vector.
    assert encoded.shape == (13,) == agent.encoder.space.shape
    assert np.allclose(encoded[7:10], near_memberships(observation["sonar"], 0.3, 0.8))
    assert np.allclose(encoded[7:10], [0.5, 1.0, 0.0])
    assert np.allclose(encoded[10:], goal_feature_vector(info["target_bearing"],
                                                         info["target_distance"]))


def test_a_saved_model_is_refused_for_another_observation():
    features = PPOAgent(tiny_config())
    config = dataclasses.replace(tiny_config("image"))
    with pytest.raises(ValueError, match="saved PPO model observes"):
        PPOAgent(config, greedy=True, model=features.save_model())


def test_the_learners_bench_times_every_learner_on_the_same_number_of_steps():
    from evofql.bench.learners import LEARNERS, measure

    seconds = measure("curve", 2, 12, seed=0)
    assert tuple(seconds) == LEARNERS
    for parts in seconds.values():
        assert parts["step"].shape == parts["env step"].shape == (24,)
        assert np.all(parts["step"] >= parts["env step"])  # a step holds its env step


def test_train_learner_ppo_runs_from_the_command_line(tmp_path, capsys):
    out = tmp_path / "run"
    command = ["train", "--learner", "ppo", "--ppo-observation", "image",
               "--ppo-reward-scale", "1e5", "--scenario", "curve", "--preset", "paper",
               "--seed", "2", "--attempts", "2", "--time-limit", "1", "--out", str(out),
               "--quiet"]
    assert main(command) == 0
    assert "2 attempts" in capsys.readouterr().out
    attempts = (out / "attempts.csv").read_bytes()
    assert main([*command, "--resume"]) == 0  # a finished run: nothing left to do
    assert "2 attempts" in capsys.readouterr().out
    assert (out / "attempts.csv").read_bytes() == attempts
    config = PPOConfig.from_dict(RunDir(out).read_settings())
    assert (config.observation, config.ppo.reward_scale, config.preset) == ("image", 1e5,
                                                                           "paper")
    assert config.r1 == preset_config("paper").r1 and config.time_limit_s == 1.0
    assert (out / "learning-curve.png").exists() and RunDir(out).is_finished()


def test_a_step_budget_ends_the_run_with_the_attempt_that_reaches_it(finished_ppo_run,
                                                                     tmp_path):
    """With ``num_steps``, the run stops after the first attempt whose steps bring it to the
    budget, and is then finished: the same attempts, bit for bit, as the run of the same
    seed without a step budget up to there; a run killed after that attempt's files finishes
    on resuming without another attempt."""
    directory, _ = finished_ppo_run
    rows = RunDir(directory).read_attempt_rows()
    budget = int(rows[0]["num_steps"]) + 1  # reached within the second attempt
    config = dataclasses.replace(tiny_config(), num_steps=budget)
    summary = PPOTrainingRun(config, tmp_path / "budget").run()
    assert summary.num_attempts == 2 and RunDir(tmp_path / "budget").is_finished()
    lines = (directory / "attempts.csv").read_text().splitlines()
    assert (tmp_path / "budget" / "attempts.csv").read_text().splitlines() == lines[:3]
    assert RunDir(tmp_path / "budget").read_settings()["num_steps"] == budget
    assert "num_steps" not in RunDir(directory).read_settings()  # unset: not written
    RunDir(tmp_path / "budget").clear_finished()  # as if killed after the last checkpoint
    again = PPOTrainingRun(config, tmp_path / "budget", resume=True)
    assert again.run() == summary and RunDir(tmp_path / "budget").is_finished()
    assert (tmp_path / "budget" / "attempts.csv").read_text().splitlines() == lines[:3]
    with pytest.raises(ValueError, match="num_steps must be >= 1"):
        dataclasses.replace(tiny_config(), num_steps=0)

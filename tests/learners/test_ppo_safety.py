"""The sonar safety routine for PPO (``--learner ppo --safety-distance D``): the routine's
steps are driven and recorded but never put into PPO's rollout buffer, as the FQL controller
neither acts nor learns on them; off unless asked for, whatever the preset."""

import dataclasses
import json

import pytest

pytest.importorskip("stable_baselines3", reason="PPO needs the optional extra: "
                    "pip install 'evofql[rl]'")

from evofql.cli import main
from evofql.learners.fql.presets import preset_config
from evofql.learners.ppo.config import PPOConfig, PPOSettings
from evofql.learners.ppo.run import PPOTrainingRun
from evofql.training.run_dir import RunDir

TINY = PPOSettings(n_steps=16, batch_size=8, n_epochs=2)


def safety_config(distance, *, time_limit_s=2.5, num_attempts=2):
    environment = preset_config("evofql", scenario="curve", seed=5,
                                num_attempts=num_attempts, time_limit_s=time_limit_s)
    return dataclasses.replace(PPOConfig.from_train_config(environment, ppo=TINY),
                               safety_distance_m=distance)


def _rows(directory, attempt):
    return RunDir(directory).read_trajectory(attempt)


def test_the_routines_steps_are_driven_and_never_learned_from(tmp_path):
    # Every central sonar reads below 1000 m, even one without an echo (999 m): the routine
    # takes every step, with a4.
    training = PPOTrainingRun(safety_config(1000.0), tmp_path / "all")
    summary = training.run()
    rows = RunDir(tmp_path / "all").read_attempts()
    assert all(int(r["num_safety_steps"]) == int(r["num_steps"]) for r in rows)
    assert {int(s["action"]) for a in (1, 2) for s in _rows(tmp_path / "all", a)} == {4}
    assert training.agent.model.num_timesteps == 0 and training.agent.num_updates == 0
    assert summary.num_attempts == 2


def test_the_buffer_holds_the_policys_steps_only(tmp_path):
    training = PPOTrainingRun(safety_config(0.7, time_limit_s=6.0, num_attempts=1),
                              tmp_path / "some")
    training.run()
    rows = _rows(tmp_path / "some", 1)
    routine = sum(int(s["safety"]) for s in rows)
    assert 0 < routine < len(rows)  # the curve's walls come within 0.7 m now and then
    assert training.agent.model.num_timesteps == len(rows) - routine
    assert training.agent.buffer.pos == (len(rows) - routine) % 16


def test_ppo_has_the_routine_only_where_asked_for(tmp_path):
    command = ["train", "--learner", "ppo", "--preset", "evofql", "--scenario", "curve",
               "--attempts", "1", "--time-limit", "0.5", "--quiet"]
    assert main([*command, "--out", str(tmp_path / "off")]) == 0
    assert "safety_distance_m" not in json.loads((tmp_path / "off" / "config.json").read_text())
    assert main([*command, "--safety-distance", "0.3", "--safety-ring-m", "0.15",
                 "--out", str(tmp_path / "on")]) == 0
    config = PPOConfig.from_dict(RunDir(tmp_path / "on").read_settings())
    assert (config.safety_distance_m, config.safety_ring_m) == (0.3, 0.15)

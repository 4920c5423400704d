"""PPO's settings and flags, checked before anything is trained (no optional extra needed)."""

import pytest

from evofql.cli import main
from evofql.learners.fql.presets import preset_config
from evofql.learners.ppo.config import PPOConfig, PPOSettings, is_ppo_settings


def test_a_ppo_config_keeps_the_environment_of_the_train_config_it_came_from():
    environment = preset_config("paper", scenario="s-curve", seed=4, num_attempts=7,
                                time_limit_s=30.0)
    config = PPOConfig.from_train_config(environment, observation="image")
    assert config.env_config() == environment
    assert PPOConfig.from_dict(config.to_dict()) == config
    assert is_ppo_settings(config.to_dict()) and not is_ppo_settings(environment.to_dict())


@pytest.mark.parametrize(("settings", "message"), [
    ({"observation": "depth"}, "observation must be one of features, features-goal, image"),
    ({"image_size": 16}, "image_size must be >= 36"),
    ({"ppo": {"n_steps": 100, "batch_size": 64}}, "must be a multiple of its batch_size"),
    ({"learner": "fql"}, "learner must be 'ppo'"),
    ({"ppo": {"reward_scale": 0.0}}, "reward_scale must be > 0"),
    ({"num_attempts": 0}, "num_attempts: must be from 1 to"),
    ({"safety_ring_m": 0.15}, "safety_ring_m extends the safety routine"),
])
def test_bad_ppo_settings_are_refused_with_the_reason(settings, message):
    data = {**PPOConfig().to_dict(), **settings}
    if "ppo" in settings:
        data["ppo"] = {**PPOSettings().__dict__, **settings["ppo"]}
    with pytest.raises(ValueError, match=message):
        PPOConfig.from_dict(data)


@pytest.mark.parametrize("flags", [["--learning-rate", "0.1"], ["--patience", "3"],
                                   ["--init-qtable", "q.json"]])
def test_train_refuses_fql_flags_for_ppo(flags, tmp_path, capsys):
    assert main(["train", "--learner", "ppo", "--out", str(tmp_path / "run"), *flags]) == 2
    assert "not for --learner ppo" in capsys.readouterr().err
    assert not (tmp_path / "run").exists()

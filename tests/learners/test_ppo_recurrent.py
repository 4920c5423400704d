"""sb3-contrib's RecurrentPPO through the project's loop (``--ppo-recurrent``): its LSTM
states stored with each step as its own ``collect_rollouts`` stores them, an attempt starting
from zero states, and a run resumed bit for bit."""

import dataclasses
import json

import numpy as np
import pytest

pytest.importorskip("sb3_contrib", reason="RecurrentPPO needs the optional extra: "
                    "pip install 'evofql[rl]' (sb3-contrib)")

import torch

from evofql.cli import main
from evofql.environment.rollout import rollout
from evofql.environment.settings import EnvSettings, make_env
from evofql.learners.fql.presets import preset_config
from evofql.learners.ppo.agent import PPOAgent
from evofql.learners.ppo.config import PPOConfig, PPOSettings
from evofql.learners.ppo.run import PPOTrainingRun
from evofql.training.run_dir import RunDir
from run_callbacks import Rewards, StopAfter

TINY_LSTM = PPOSettings(n_steps=16, batch_size=8, n_epochs=2, recurrent=True)


def parameters(agent):
    return torch.cat([p.detach().flatten().clone() for p in agent.model.policy.parameters()])


def lstm_config(*, seed=5, time_limit_s=2.5, num_attempts=3):
    environment = preset_config("tuned", scenario="curve", seed=seed,
                                num_attempts=num_attempts, time_limit_s=time_limit_s)
    return PPOConfig.from_train_config(environment, observation="features-goal",
                                       ppo=TINY_LSTM)


def test_each_step_is_stored_with_the_lstm_states_it_was_taken_from():
    config = lstm_config(num_attempts=1, time_limit_s=1.0)  # 10 steps, no update
    agent = PPOAgent(config)
    assert type(agent.model).__name__ == "RecurrentPPO"
    assert type(agent.model.policy).__name__ == "RecurrentActorCriticPolicy"
    env = make_env(EnvSettings.of(config))
    results = rollout(env, agent, num_attempts=1, seed=config.seed)
    env.close()
    steps = results[0].num_steps
    assert steps == 10 and agent.buffer.pos == 10 and agent.num_updates == 0
    hidden = agent.buffer.hidden_states_pi[:steps, 0, 0]
    assert not np.any(hidden[0])  # the attempt starts from zero states
    assert np.all(np.any(hidden[1:], axis=1))  # then from those the last step left
    # Replay the stored observations through the policy: each next stored state is what
    # the LSTM gives from the one before.
    states = agent._zero_states()
    with torch.no_grad():
        for k in range(steps - 1):
            starts = torch.tensor([float(agent.buffer.episode_starts[k, 0])])
            _, _, _, states = agent.model.policy(
                torch.as_tensor(agent.buffer.observations[k]), states, starts)
            np.testing.assert_allclose(states.pi[0][0, 0].numpy(), hidden[k + 1], rtol=1e-6)
            np.testing.assert_allclose(states.vf[1][0, 0].numpy(),
                                       agent.buffer.cell_states_vf[k + 1, 0, 0], rtol=1e-6)


def test_a_cut_step_is_bootstrapped_with_the_critics_states():
    config = lstm_config(time_limit_s=0.3, num_attempts=1)
    config = dataclasses.replace(config, ppo=dataclasses.replace(config.ppo, reward_scale=1e5))
    agent = PPOAgent(config)
    env = make_env(EnvSettings.of(config))
    rewards = Rewards()
    results = rollout(env, agent, num_attempts=1, seed=config.seed, callbacks=[rewards])
    env.close()
    assert results[0].outcome == "timeout" and results[0].num_steps == 3
    expected = rewards.rewards[2] * 1e5 + 0.99 * agent.value(agent._obs)
    assert agent.buffer.rewards[2, 0] == pytest.approx(expected, rel=1e-5)
    # With zeroed states the critic says something else: the states are used.
    assert agent.value(agent._obs) != agent.value(agent._obs, episode_start=True)


@pytest.fixture(scope="module")
def finished_lstm_run(tmp_path_factory):
    directory = tmp_path_factory.mktemp("lstm-run")
    summary = PPOTrainingRun(lstm_config(), directory).run()
    return directory, summary


def test_a_resumed_recurrent_run_ends_as_one_that_never_stopped(finished_lstm_run, tmp_path):
    directory, summary = finished_lstm_run
    with pytest.raises(KeyboardInterrupt):
        PPOTrainingRun(lstm_config(), tmp_path).run([StopAfter(1)])
    stopped = PPOTrainingRun(lstm_config(), tmp_path, resume=True)
    assert 0 < stopped.agent.buffer.pos < 16
    assert np.any(stopped.agent.buffer.hidden_states_vf[1:stopped.agent.buffer.pos])
    assert stopped.run() == summary
    for name in ["attempts.csv", *(f"trajectories/attempt-{k:04d}.csv" for k in (1, 2, 3))]:
        assert (tmp_path / name).read_bytes() == (directory / name).read_bytes(), name
    models = [PPOAgent(lstm_config(), greedy=True, model=RunDir(d).load_ppo_model())
              for d in (tmp_path, directory)]
    assert torch.equal(*map(parameters, models))


def test_a_recurrent_runs_model_is_evaluated_and_named(finished_lstm_run, tmp_path):
    directory, _ = finished_lstm_run
    assert main(["evaluate", str(directory), "--episodes", "1", "--out", str(tmp_path)]) == 0
    evaluation = json.loads((tmp_path / "evaluation.json").read_text())
    assert evaluation["policy"] == "ppo-lstm-features-goal-greedy"


def test_the_recurrent_flag_of_train(tmp_path):
    out = tmp_path / "run"
    assert main(["train", "--learner", "ppo", "--ppo-recurrent", "--ppo-observation",
                 "features", "--scenario", "curve", "--attempts", "1", "--time-limit", "0.5",
                 "--quiet", "--out", str(out)]) == 0
    settings = RunDir(out).read_settings()
    assert settings["ppo"]["recurrent"] is True
    assert PPOConfig.from_dict(settings).learner_name == "ppo-lstm-features"

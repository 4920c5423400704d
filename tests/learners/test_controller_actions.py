"""``controller_actions`` 3: the controller chooses among a1–a3, a4 is the safety routine's
alone; its table's columns, its trajectories, its resume and its frozen evaluation."""

import dataclasses

import numpy as np
import pytest

from evofql.experiments.evaluations import trained_agent
from evofql.learners.fql.agent import FQLAgent, agent_settings
from evofql.learners.fql.config import TrainConfig
from evofql.learners.fql.presets import preset_config
from evofql.learners.fql.run import TrainingRun
from evofql.learners.fql.safety import A4_ESCAPE
from evofql.training.run_dir import RunDir
from evofql.world.robot import NO_DETECTION
from run_callbacks import StopAfter
from run_files import run_files


def three_action_config():
    """Three 3 s attempts of the ``evofql`` preset across the train layouts, exploring
    half the time (so that every action the controller has is drawn)."""
    config = preset_config("evofql", num_attempts=3, seed=4, time_limit_s=3.0,
                           layouts="corridor,maze", controller_actions=3)
    return dataclasses.replace(config, fql=dataclasses.replace(config.fql, exploration=0.5))


@pytest.fixture(scope="module")
def three_action_run(tmp_path_factory):
    directory = tmp_path_factory.mktemp("three-actions")
    TrainingRun(three_action_config(), directory).run()
    return directory


def test_three_actions_need_the_routine_and_leave_the_old_configs_alone():
    assert "controller_actions" not in preset_config("evofql").to_dict()
    config = three_action_config()
    assert config.to_dict()["controller_actions"] == 3
    assert TrainConfig.from_dict(config.to_dict()) == config
    assert config.qtable_shape == (config.perception.num_rules, 3)
    with pytest.raises(ValueError, match="set safety_distance_m too"):
        preset_config("paper", controller_actions=3)
    with pytest.raises(ValueError, match="controller_actions"):
        TrainConfig.from_dict({**config.to_dict(), "controller_actions": 2})


def test_the_table_has_three_columns_and_a4_comes_only_from_the_routine(three_action_run):
    run = RunDir(three_action_run)
    assert np.asarray(run.load_qtable(num_rules=8, num_actions=3)).shape == (8, 3)
    steps = []
    for attempt in (1, 2, 3):
        steps += run.read_trajectory(attempt)
    chosen = {int(s["action"]) for s in steps if s["safety"] == "0"}
    assert chosen == {1, 2, 3}  # a1–a3, each drawn, never a4


def test_a4_is_the_routines_when_a_wall_is_ahead():
    config = three_action_config()
    rng = np.random.default_rng(0)
    agent = FQLAgent(**agent_settings(config), rng=rng, greedy=True)
    agent.perception.strengths = np.eye(8)[0]  # rule 1 alone fires
    clear, blocked = np.full(16, NO_DETECTION), np.full(16, NO_DETECTION)
    blocked[3] = 0.2  # a central sonar below the routine's 0.3 m
    for best in range(3):
        agent.controller.set_q(np.eye(3)[best][None, :].repeat(8, axis=0))
        assert agent.act({"sonar": clear}, {}) == best
        assert agent.act({"sonar": blocked}, {}) == A4_ESCAPE


def test_a_three_action_run_resumes_bit_for_bit(three_action_run, tmp_path):
    with pytest.raises(KeyboardInterrupt):
        TrainingRun(three_action_config(), tmp_path).run([StopAfter(1)])
    TrainingRun(three_action_config(), tmp_path, resume=True).run()
    assert run_files(tmp_path) == run_files(three_action_run)


def test_its_frozen_table_drives_with_three_actions(three_action_run):
    agent, kind = trained_agent(RunDir(three_action_run), seed=0)
    assert kind == "fql-greedy" and agent.q.shape == (8, 3)

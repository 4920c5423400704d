"""The one control loop: callbacks, numbering, early stops, and the FQL agent behind it."""

import dataclasses

import numpy as np
import pytest

from evofql.baselines.scripted import ScriptedAgent
from evofql.environment.navigation_env import NavigationEnv
from evofql.environment.rollout import Callback, attempt_seed, rollout
from evofql.learners.fql.agent import FQLAgent
from evofql.world.scenario import load_scenario


@pytest.fixture(scope="module")
def env():
    scenario_env = NavigationEnv(dataclasses.replace(load_scenario("curve"), time_limit_s=1.0))
    yield scenario_env
    scenario_env.close()


class Log(Callback):
    def __init__(self, stop_at_step=None, stop_after_attempt=None):
        self.events = []
        self.stop_at_step, self.stop_after_attempt = stop_at_step, stop_after_attempt

    def on_attempt_start(self, attempt, observation, info):
        self.events.append(("start", attempt))

    def on_step(self, step):
        self.events.append(("step", step.attempt, step.index))
        if self.stop_at_step is not None and len(self.events) >= self.stop_at_step:
            return False
        return None

    def on_attempt_end(self, result):
        self.events.append(("end", result.attempt, result.outcome))
        return result.attempt != self.stop_after_attempt


def test_attempts_are_numbered_from_first_attempt_and_every_hook_fires_in_order(env):
    log = Log()
    results = rollout(env, ScriptedAgent([0]), num_attempts=2, first_attempt=5,
                      callbacks=[log])
    assert [r.attempt for r in results] == [5, 6]
    assert all(r.outcome == "timeout" and r.num_steps == 10 for r in results)  # 1 s / 0.1 s
    assert log.events[0] == ("start", 5)
    assert log.events[1:11] == [("step", 5, i) for i in range(1, 11)]
    assert log.events[11] == ("end", 5, "timeout") and log.events[12] == ("start", 6)
    assert results[0].path_length_m == pytest.approx(0.195 * 1.0, rel=0.1)  # a1 for 1 s


def test_callbacks_stop_the_rollout(env):
    mid = Log(stop_at_step=4)
    assert rollout(env, ScriptedAgent([0]), num_attempts=3, callbacks=[mid]) == []
    assert mid.events[-1] == ("step", 1, 3)
    between = Log(stop_after_attempt=1)
    assert len(rollout(env, ScriptedAgent([0]), num_attempts=3, callbacks=[between])) == 1


def test_step_records_carry_the_agent_s_details(env):
    class Keep(Callback):
        def __init__(self):
            self.rows = []

        def on_step(self, step):
            self.rows.append(step.record())

    keep = Keep()
    rollout(env, FQLAgent(rng=np.random.default_rng(0)), num_attempts=1, callbacks=[keep])
    row = keep.rows[-1]
    assert row["step"] == len(keep.rows) and 1 <= row["action"] <= 4
    assert 1 <= row["top_rule"] <= 8 and len(row["densities"].split()) == 3
    assert row["safety"] == 0


def test_greedy_agent_takes_the_best_action_and_learns_nothing(env):
    q = np.zeros((8, 4))
    q[:, 2] = 1.0  # every rule's best action is a3
    agent = FQLAgent(rng=np.random.default_rng(0), q=q, greedy=True)

    class Actions(Callback):
        def __init__(self):
            self.taken = []

        def on_step(self, step):
            self.taken.append(step.transition.action)

    actions = Actions()
    rollout(env, agent, num_attempts=1, callbacks=[actions])
    assert set(actions.taken) == {2}
    assert np.array_equal(agent.q, q)


def test_a_learning_agent_changes_its_table(env):
    agent = FQLAgent(rng=np.random.default_rng(0))
    rollout(env, agent, num_attempts=1)
    assert np.any(agent.q != 0)


def test_attempt_seeds_differ_between_attempts_and_are_reproducible():
    seeds = [attempt_seed(0, a) for a in range(1, 50)]
    assert len(set(seeds)) == len(seeds)
    assert attempt_seed(0, 3) == attempt_seed(0, 3) != attempt_seed(1, 3)


def test_an_online_greedy_agent_learns_within_an_episode_and_starts_each_from_the_trained_table(
        env):
    from evofql.control.fuzzy_q import FQLSettings
    from evofql.learners.fql.agent import OnlineGreedyAgent
    q = np.zeros((8, 4))
    q[:, 0] = 1e-3  # every rule's best action is a1, by far

    class Episodes(Callback):
        """The table after each episode's first step and at its end; the actions."""

        def __init__(self):
            self.after_first, self.at_end, self.actions = [], [], []

        def on_step(self, step):
            if step.index == 1:
                self.after_first.append(agent.q)
                self.actions.append([])
            self.actions[-1].append(step.transition.action)

        def on_attempt_end(self, result):
            self.at_end.append(agent.q)

    agent = OnlineGreedyAgent(rng=np.random.default_rng(0), q=q,
                              fql=FQLSettings(exploration=0.5))
    episodes = Episodes()
    rollout(env, agent, num_attempts=2, callbacks=[episodes])
    assert agent.controller.settings.exploration == 0.0  # greedy whatever the run's ε
    learned = np.abs(episodes.at_end[0] - q).max()
    assert learned > 0  # it learned during the first episode, and the second began from the
    # trained table again: one step's update away from it, not the first episode's changes
    assert np.abs(episodes.after_first[1] - q).max() < learned / 2
    assert all(actions[0] == 0 for actions in episodes.actions)  # the best action first

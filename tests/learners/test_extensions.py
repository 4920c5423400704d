"""The extensions the paper proposes in Section V: more regions, a wider field of view, a
sonar safety routine, and flow features for other learners."""

import dataclasses

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from evofql.environment.features import FlowFeatures
from evofql.environment.navigation_env import NavigationEnv
from evofql.learners.fql.presets import preset_config
from evofql.learners.fql.run import TrainingRun
from evofql.perception.pipeline import PerceptionSettings
from evofql.sim.mujoco_backend import MujocoBackend
from evofql.training.files import load_qtable, save_qtable
from evofql.world.scenario import parse_scenario


def test_a_wider_field_of_view_sees_a_wall_beside_the_robot():
    # A pillar at 45° to the left is outside the 60° view but inside a 120° one: the
    # frames differ from those of the same world without it only with the wider view.
    def world(with_pillar):
        walls = [{"from": [-5, -1], "to": [-5, 1]}]  # behind the robot, never seen
        if with_pillar:
            walls.append({"center": [1.0, 1.0], "size": [0.3, 0.3], "height": 2.0})
        return parse_scenario({"start": {"x": 0, "y": 0}, "target": {"x": 3, "y": 3},
                               "walls": walls}, "side", "side")

    for fov, sees in ((60, False), (120, True)):
        frames = [MujocoBackend(world(p), camera_fov_deg=fov).camera_frame() for p in (0, 1)]
        assert (not np.array_equal(*frames)) == sees
    with pytest.raises(ValueError, match="camera_fov_deg"):
        MujocoBackend(world(False), camera_fov_deg=200)


def test_five_regions_train_a_32_rule_table(tmp_path):
    config = preset_config("tuned", num_attempts=1, time_limit_s=1.0)
    config = dataclasses.replace(config, perception=PerceptionSettings(num_regions=5))
    TrainingRun(config, tmp_path).run()
    assert load_qtable(tmp_path / "qtable.json", num_rules=32, num_actions=4).shape == (32, 4)


def test_the_safety_routine_takes_over_near_a_wall(tmp_path):
    scenario = tmp_path / "wall.yaml"
    scenario.write_text("start: {x: 0, y: 0}\ntarget: {x: 3, y: 3}\n"
                        "walls: [{from: [1.0, -2], to: [1.0, 2]}]\n")
    forward = tmp_path / "forward.json"  # every rule prefers a1: straight at the wall
    save_qtable(forward, np.tile([1.0, 0.0, 0.0, 0.0], (8, 1)))
    config = preset_config("tuned", scenario=str(scenario), num_attempts=1, time_limit_s=8.0,
                           init_qtable=str(forward))
    config = dataclasses.replace(config, safety_distance_m=0.5)
    run = TrainingRun(config, tmp_path / "run")
    learned = []
    learn = run.agent.controller.learn
    run.agent.controller.learn = lambda *a, **k: learned.append(1) or learn(*a, **k)
    run.run()
    rows = (tmp_path / "run" / "trajectories" / "attempt-0001.csv").read_text().splitlines()[1:]
    safety = [line.split(",")[-1] == "1" for line in rows]
    actions = [line.split(",")[5] for line in rows]
    assert any(safety)
    assert all(a == "4" for a, s in zip(actions, safety, strict=True) if s)
    assert len(learned) == len(rows) - sum(safety)  # no learning on the routine's steps


def test_flow_features_pass_the_checker_and_see_walls():
    env = FlowFeatures(NavigationEnv("curve"))
    with pytest.warns(UserWarning, match="different from the unwrapped"):
        check_env(env, skip_render_check=True)
    features, _ = env.reset(seed=0)
    assert features.shape == (3 + 4,) and features.dtype == np.float32
    assert np.all(features[:3] == 0)  # no flow on the first frame
    for _ in range(3):
        features, *_ = env.step(0)
    assert features[:3].max() == pytest.approx(1.0)  # eq. (3): the densest region is 1

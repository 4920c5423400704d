"""The Gymnasium environment: the checker, episode ends, determinism, pluggable rewards."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import evofql  # noqa: F401  (registers the environments)
from evofql.environment.navigation_env import ENV_IDS, LAYOUTS_ENV_ID, NavigationEnv
from evofql.world import robot
from evofql.world.scenario import parse_scenario


def scenario(walls, target=(5.0, 5.0), time_limit_s=120.0, **start):
    return parse_scenario({
        "time_limit_s": time_limit_s,
        "start": {"x": 0.0, "y": 0.0, "yaw_deg": 0.0, **start},
        "target": {"x": target[0], "y": target[1], "radius": 0.3},
        "walls": walls,
    }, "test", "test")


@pytest.mark.parametrize("env_id", sorted([*ENV_IDS, LAYOUTS_ENV_ID]))
def test_registered_envs_pass_the_checker(env_id):
    env = gym.make(env_id)
    check_env(env.unwrapped, skip_render_check=True)
    obs, info = env.reset(seed=1)
    assert obs["image"].shape == (256, 256, 3) and obs["sonar"].dtype == np.float32
    assert set(info) >= {"x", "y", "yaw", "target_distance", "collision", "success"}
    env.close()


def test_the_layouts_env_draws_a_layout_of_the_families_asked_for():
    env = gym.make(LAYOUTS_ENV_ID, layouts=("maze",), split="validation")
    env.reset(seed=4)
    layout = env.unwrapped.scenario.layout
    assert layout.family == "maze" and layout.split == "validation"
    env.close()


def test_env_from_a_scenario_file(tmp_path):
    path = tmp_path / "box.yaml"
    path.write_text("start: {x: 0, y: 0}\ntarget: {x: 1, y: 0}\n"
                    "walls:\n  - {from: [3, -1], to: [3, 1]}\n")
    env = gym.make("evofql/Curve-v0", scenario=str(path))
    assert env.unwrapped.scenario.name == "box"
    env.close()


def rollout(env, actions, seed):
    obs, _ = env.reset(seed=seed)
    frames, sonars, poses = [obs["image"]], [obs["sonar"]], []
    for action in actions:
        obs, _, terminated, truncated, info = env.step(action)
        frames.append(obs["image"])
        sonars.append(obs["sonar"])
        poses.append((info["x"], info["y"], info["yaw"]))
        if terminated or truncated:
            break
    return np.stack(frames), np.stack(sonars), np.array(poses)


def test_same_seed_same_frames_sonars_and_poses_bit_for_bit():
    actions = np.random.default_rng(0).integers(0, 4, size=40)
    first = rollout(NavigationEnv("s-curve"), actions, seed=3)
    second = rollout(NavigationEnv("s-curve"), actions, seed=3)
    for a, b in zip(first, second, strict=True):
        assert a.shape == b.shape and a.tobytes() == b.tobytes()


def test_collision_fires_at_the_threshold_distance():
    # Drive straight at a wall; the episode ends on the first step at which a central
    # sonar reads <= 0.14 m, and not before.
    env = NavigationEnv(scenario([{"from": [1.0, -2], "to": [1.0, 2]}]))
    obs, _ = env.reset(seed=0)
    central = list(robot.CENTRAL_SONARS)
    last_clear = None
    for _ in range(100):
        obs, reward, terminated, truncated, info = env.step(0)
        if terminated:
            break
        last_clear = obs["sonar"][central].min()
    assert terminated and info["collision"] and not info["success"] and not truncated
    assert obs["sonar"][central].min() <= 0.14 < last_clear
    assert reward == pytest.approx(-2e-5)  # R1's first condition: -2 alpha


def test_contact_the_central_sonars_cannot_see_ends_the_episode():
    # A wall 7.75 cm behind the body: backing up with a4 touches it with the rear, which
    # the forward-facing central sonars never see.
    env = NavigationEnv(scenario([{"from": [-0.4, -1], "to": [-0.4, 1]}]))
    env.reset(seed=0)
    for _ in range(40):
        obs, reward, terminated, _, info = env.step(3)
        if terminated:
            break
    assert terminated and info["collision"] and env.backend.body_contact()
    assert obs["sonar"][list(robot.CENTRAL_SONARS)].min() > 0.14
    assert reward == pytest.approx(-2e-5)


def test_reaching_the_target_succeeds():
    env = NavigationEnv(scenario([{"from": [3, -1], "to": [3, 1]}], target=(0.6, 0.0)))
    env.reset(seed=0)
    for _ in range(30):
        _, _, terminated, _, info = env.step(0)
        if terminated:
            break
    assert terminated and info["success"] and not info["collision"]
    assert info["target_distance"] <= 0.3


def test_time_limit_truncates():
    env = NavigationEnv(scenario([{"from": [5, -1], "to": [5, 1]}], time_limit_s=0.5))
    env.reset(seed=0)
    ends = [env.step(1)[2:4] for _ in range(5)]
    assert ends[:4] == [(False, False)] * 4 and ends[4] == (False, True)


def test_reward_is_pluggable():
    seen = []

    def reward(step):
        seen.append(step)
        return 42.0

    env = NavigationEnv("curve", reward=reward)
    env.reset(seed=0)
    _, value, *_ = env.step(0)
    assert value == 42.0 and seen[0].sonar.shape == (16,)
    assert seen[0].target_distance < seen[0].target_distance_prev  # a1 heads for the target
    env_r0 = NavigationEnv("curve", reward="r0")
    env_r0.reset(seed=0)
    assert env_r0.step(0)[1] == pytest.approx(1e-5)


def test_rgb_array_render_returns_the_frame():
    env = NavigationEnv("curve", render_mode="rgb_array")
    obs, _ = env.reset(seed=0)
    assert env.render() is obs["image"]
    with pytest.raises(ValueError, match="render_mode"):
        NavigationEnv("curve", render_mode="human")

"""The baselines that need no learning (issue 15): their decisions on hand-made inputs, and
their evaluation through ``evofql evaluate --policy`` on a short scenario."""

import json
from pathlib import Path

import numpy as np
import pytest

from evofql.baselines.braitenberg import (
    BraitenbergPolicy,
    braitenberg_action,
    braitenberg_wheel_speeds,
    detections,
)
from evofql.baselines.floors import ForwardPolicy, RandomPolicy
from evofql.baselines.flow_balance import (
    ESCAPE,
    FORWARD,
    LEFT,
    RIGHT,
    FlowBalancePolicy,
    FlowBalanceSettings,
    centre_divergence,
    depth_ahead_m,
    flow_balance_action,
)
from evofql.baselines.registry import BASELINES, make_baseline
from evofql.cli import main
from evofql.commands.evaluate import BASELINE_NAMES
from evofql.perception.egomotion import RotationalFlow
from evofql.perception.pipeline import PerceptionOutput
from evofql.world import robot

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
SETTINGS = FlowBalanceSettings(turn_m=0.45, escape_m=0.31, min_forward_m=0.01,
                               max_yaw_change_rad=0.01)
GRID = (128, 128)


def _expansion(rate, shape=GRID, factor=2):
    """u = rate · x, v = rate · y around the principal point, full-frame px on the grid."""
    rows, cols = (np.indices(shape, dtype=np.float64) + 0.5) * factor
    x, y = cols - shape[1] * factor / 2, rows - shape[0] * factor / 2
    return np.stack([rate * x, rate * y]).astype(np.float32)


# --- flow balance --------------------------------------------------------------------------

def test_more_flow_on_the_right_turns_left_and_on_the_left_turns_right():
    assert flow_balance_action(1.0, 2.0, np.inf, SETTINGS) == LEFT
    assert flow_balance_action(2.0, 1.0, np.inf, SETTINGS) == RIGHT


def test_balanced_flow_drives_on_within_the_deadband():
    assert flow_balance_action(1.0, 1.1, np.inf, SETTINGS) == FORWARD
    assert flow_balance_action(0.0, 0.0, np.inf, SETTINGS) == FORWARD


def test_a_wall_ahead_turns_and_a_near_one_escapes():
    assert flow_balance_action(1.0, 1.0, 0.40, SETTINGS) == LEFT
    assert flow_balance_action(1.1, 1.0, 0.40, SETTINGS) == RIGHT
    assert flow_balance_action(1.0, 3.0, 0.20, SETTINGS) == ESCAPE


def test_thresholds_come_from_the_drive_and_grow_with_a_wider_arc():
    default = FlowBalanceSettings.from_drive()
    assert 0 < default.escape_m < default.turn_m
    assert default.turn_m - default.escape_m == pytest.approx(0.14)  # d_l
    wider = FlowBalanceSettings.from_drive(robot.DriveSettings(turn_inner_rad_s=1.0))
    assert wider.escape_m > default.escape_m


def test_centre_divergence_of_an_expansion_is_twice_its_rate():
    assert centre_divergence(_expansion(0.05), grid_factor=2) == pytest.approx(0.10)
    # A uniform translation does not diverge; a sharp turn of the camera (0.1 rad in one
    # period) diverges by a fifth of what a wall 0.5 m ahead does at a1's 0.0195 m a period.
    uniform = np.ones((2, *GRID), dtype=np.float32) * 3.0
    assert centre_divergence(uniform, grid_factor=2) == pytest.approx(0.0, abs=1e-12)
    turn = RotationalFlow(GRID, fov_deg=60.0, factor=2)(0.1)
    assert abs(centre_divergence(turn, grid_factor=2)) < 0.2 * (2 * 0.0195 / 0.5)


def test_centre_divergence_ignores_pixels_without_weight():
    flow = _expansion(0.05)
    flow[:, :64] = 40.0  # garbage where the image has no texture
    weights = np.zeros(GRID)
    weights[64:] = 1.0
    assert centre_divergence(flow, weights, grid_factor=2) == pytest.approx(0.10)
    assert centre_divergence(flow, np.zeros(GRID), grid_factor=2) == 0.0
    with pytest.raises(ValueError, match="odd number"):
        centre_divergence(flow, num_regions=4)


def test_depth_ahead_from_divergence_and_displacement():
    assert depth_ahead_m(2 * 0.02 / 0.5, 0.02) == pytest.approx(0.5)
    assert depth_ahead_m(-2 * 0.02 / 0.5, -0.02) == pytest.approx(0.5)  # reversing
    assert depth_ahead_m(0.0, 0.02) == np.inf
    assert depth_ahead_m(0.1, 0.0) == np.inf


def _perceived(policy, flow, rotational=None):
    policy.perception.seen = PerceptionOutput(
        flow=flow, densities=np.zeros(3), strengths=np.full(8, 1 / 8),
        rotational_flow=rotational)
    rng = np.random.default_rng(0)
    image = rng.integers(0, 256, (*robot.CAMERA_RESOLUTION, 3), dtype=np.uint8)
    return policy.act({"image": image, "sonar": np.full(16, 999.0)}, {})


def test_the_policy_steers_by_the_translational_flow_only():
    policy = FlowBalancePolicy()
    flow = np.zeros((2, *GRID), dtype=np.float32)
    flow[0, :, 86:] = 4.0  # the right strip moves: a near wall on the right
    assert _perceived(policy, flow) == LEFT
    # The same total flow, all of it the robot's own turn: nothing near.
    assert _perceived(policy, flow, rotational=flow.copy()) == FORWARD
    assert policy.step_details()["right_flow"] == 0.0


def _step(policy, action, x, yaw, image):
    from evofql.environment.rollout import Transition
    info = {"x": x, "y": 0.0, "yaw": yaw}
    policy.observe(Transition(action, 0.0, {"image": image, "sonar": np.full(16, 999.0)},
                              info, False, False))


def test_an_escape_turns_a_quarter_turn_then_looks_again():
    policy = FlowBalancePolicy()
    image = np.random.default_rng(1).integers(0, 256, (*robot.CAMERA_RESOLUTION, 3),
                                              dtype=np.uint8)
    policy.reset({"image": image, "sonar": np.full(16, 999.0)}, {"x": 0.0, "y": 0.0, "yaw": 0.0})
    _step(policy, FORWARD, 0.02, 0.0, image)  # a full a1 step: the flow may be read
    # The centre expands as a wall 0.2 m ahead would after 0.02 m (below escape_m).
    assert _perceived(policy, _expansion(2 * 0.02 / 0.2)) == ESCAPE
    yaw, actions = 0.0, []
    for _ in range(5):
        yaw -= 0.5  # each a4 turns the robot right by 0.5 rad
        _step(policy, ESCAPE, 0.02, yaw, image)
        actions.append(policy.act({"image": image}, {}))
    # a4 until the turn exceeds 90° (after the fourth), then one a1 to look again.
    assert actions[:3] == [ESCAPE] * 3 and actions[3] == FORWARD


def test_the_flow_is_not_read_after_a_turn_or_a_short_step():
    policy = FlowBalancePolicy()
    image = np.zeros((*robot.CAMERA_RESOLUTION, 3), dtype=np.uint8)
    policy.reset({"image": image, "sonar": np.full(16, 999.0)}, {"x": 0.0, "y": 0.0, "yaw": 0.0})
    near_right = np.zeros((2, *GRID), dtype=np.float32)
    near_right[0, :, 86:] = 4.0
    _step(policy, LEFT, 0.02, 0.0, image)
    assert _perceived(policy, near_right) == FORWARD  # after a2: look first
    _step(policy, FORWARD, 0.025, 0.0, image)  # a1 that moved only 5 mm
    assert _perceived(policy, near_right) == FORWARD
    _step(policy, FORWARD, 0.045, 0.0, image)  # a full a1 step: now it reads the flow
    assert _perceived(policy, near_right) == LEFT


def test_flow_balance_needs_an_odd_number_of_regions():
    from evofql.perception.pipeline import PerceptionSettings

    with pytest.raises(ValueError, match="odd perception setting num_regions"):
        FlowBalancePolicy(perception=PerceptionSettings(num_regions=4))


# --- Braitenberg ----------------------------------------------------------------------------

def _sonar(**ranges):
    sonar = np.full(robot.NUM_SONARS, robot.NO_DETECTION)
    for index, distance in ranges.items():
        sonar[int(index[1:])] = distance
    return sonar


def test_detections_follow_the_demo_ramp():
    detect = detections(_sonar(s0=0.1, s1=0.2, s2=0.35, s3=0.5, s4=0.9))
    assert detect[:6].tolist() == pytest.approx([1.0, 1.0, 0.5, 0.0, 0.0, 0.0])
    assert detect[6:].sum() == 0.0


def test_braitenberg_turns_away_from_an_obstacle():
    assert braitenberg_wheel_speeds(_sonar()) == (2.0, 2.0)
    left, right = braitenberg_wheel_speeds(_sonar(s1=0.25))  # front left
    assert right < left
    assert braitenberg_action(left, right) == RIGHT
    left, right = braitenberg_wheel_speeds(_sonar(s6=0.25))  # front right
    assert braitenberg_action(left, right) == LEFT
    policy = BraitenbergPolicy()
    assert policy.act({"sonar": _sonar()}, {}) == FORWARD
    head_on = _sonar(**{f"s{i}": 0.2 for i in range(8)})
    assert policy.act({"sonar": head_on}, {}) == ESCAPE
    assert policy.step_details()["left_rad_s"] == pytest.approx(2.0 - 7.2)


def test_braitenberg_maps_wheel_speeds_by_curvature():
    assert braitenberg_action(2.0, 2.0) == FORWARD
    assert braitenberg_action(0.5, 2.0) == LEFT
    assert braitenberg_action(0.2, 0.5) == LEFT  # slow, but as curved as a2
    assert braitenberg_action(1.9, 2.0) == FORWARD
    assert braitenberg_action(2.0, -1.0) == RIGHT  # still forward overall, sharply right
    assert braitenberg_action(-1.0, 0.5) == ESCAPE  # the demo would back away


# --- floors and the registry ---------------------------------------------------------------

def test_random_is_uniform_over_the_four_actions_and_seeded():
    policy = RandomPolicy(np.random.default_rng(3))
    draws = [policy.act({}, {}) for _ in range(4000)]
    counts = np.bincount(draws, minlength=4)
    assert counts.min() > 850 and counts.max() < 1150
    again = RandomPolicy(np.random.default_rng(3))
    assert [again.act({}, {}) for _ in range(50)] == draws[:50]


def test_forward_always_drives_a1():
    assert {ForwardPolicy().act({}, {}) for _ in range(5)} == {FORWARD}


def test_every_name_makes_a_policy_and_the_cli_knows_them_all():
    assert BASELINE_NAMES == BASELINES
    for name in BASELINES:
        assert callable(make_baseline(name).act)
    with pytest.raises(ValueError, match="unknown baseline policy 'bees'"):
        make_baseline("bees")


# --- through evaluate -----------------------------------------------------------------------

@pytest.mark.parametrize("name", BASELINES)
def test_baselines_run_through_evaluate(name, tmp_path, capsys):
    out = tmp_path / name
    scenario = SCENARIOS / "short-corridor.yaml"
    assert main(["evaluate", "--policy", name, "--scenario", str(scenario),
                 "--episodes", "2", "--out", str(out)]) == 0
    assert f"2 {name} episodes on short-corridor" in capsys.readouterr().out
    summary = json.loads((out / "evaluation.json").read_text())
    assert summary["policy"] == name and summary["num_episodes"] == 2
    rates = summary["success_rate"] + summary["collision_rate"] + summary["timeout_rate"]
    assert rates == pytest.approx(1.0)
    if name in ("forward", "flow-balance"):
        # Straight down a clear corridor to a target 1.2 m ahead: both get there.
        assert summary["success_rate"] == 1.0 and summary["spl"] > 0.5


def test_flow_balance_sees_the_end_wall_of_a_dead_end_before_it_hits_it():
    from evofql.environment.navigation_env import NavigationEnv
    from evofql.environment.rollout import Callback, rollout
    class Actions(Callback):
        def __init__(self):
            self.actions, self.first_escape_x = [], None

        def on_step(self, step):
            self.actions.append(step.transition.action)
            if step.transition.action == ESCAPE and self.first_escape_x is None:
                self.first_escape_x = step.transition.info["x"]

    env = NavigationEnv(SCENARIOS / "dead-end.yaml")
    seen = Actions()
    try:
        rollout(env, FlowBalancePolicy(), num_attempts=1, callbacks=[seen])
    finally:
        env.close()
    # Straight at the end wall (its face at x = 2.95): a1 until the divergence says it is
    # near, then the escape, while the body (0.18 m ahead of the axle) is still clear of it.
    first_turn = next(i for i, a in enumerate(seen.actions) if a != FORWARD)
    assert first_turn > 50
    assert seen.first_escape_x is not None and seen.first_escape_x < 2.95 - 0.18 - 0.05


@pytest.mark.parametrize("argv, message", [
    (["evaluate"], "needs RUN_DIR"),
    (["evaluate", "somewhere", "--policy", "random", "--scenario", "curve"], "not both"),
    (["evaluate", "--policy", "random"], "needs --scenario"),
    (["evaluate", "somewhere", "--scenario", "curve"], "somewhere: no config.json"),
])
def test_evaluate_says_which_form_it_needs(argv, message, capsys):
    assert main(argv) == 2
    assert message in capsys.readouterr().err

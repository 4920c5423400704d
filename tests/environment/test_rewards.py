"""R0 and R1 (Table II) at points of every condition, its boundaries and the 999 case."""

import itertools
import math

import numpy as np
import pytest

from evofql.environment.rewards import (
    R0Reward,
    R0Settings,
    R1Reward,
    R1Settings,
    SensorStep,
    make_reward,
    r0,
    r1,
)

ALPHA = 1e-5
TUNED = {"d_max_cap": 1.0, "progress_gain": 500.0}


def approx(value):
    return pytest.approx(value, rel=1e-12, abs=0.0)


# --- condition 1: d_min ≤ d_l → −2α ------------------------------------------------------


@pytest.mark.parametrize("settings", [{}, TUNED])
def test_condition1_collision(settings):
    assert r1(0.10, 0.50, 0.80, 2.0, 2.02, **settings) == approx(-2 * ALPHA)
    # boundary d_min = d_l = 0.14 belongs to condition 1 (≤)
    assert r1(0.14, 0.50, 0.80, 2.0, 2.02, **settings) == approx(-2 * ALPHA)
    # condition 1 comes first even though d_min ≥ pd_min would meet condition 2
    assert r1(0.10, 0.05, 0.80, 2.0, 2.02, **settings) == approx(-2 * ALPHA)


def test_just_above_d_l_is_not_a_collision():
    # d_min = 0.15 ≥ pd_min = 0.15: condition 2, α + α·(2.02 − 2)/2 = 1.01α
    assert r1(0.15, 0.15, 0.80, 2.0, 2.02) == approx(1.01 * ALPHA)


def test_custom_alpha_and_d_l():
    assert r1(0.25, 0.5, 0.8, 2.0, 2.0, alpha=2.0, d_l=0.3) == -4.0


# --- condition 2: d_min ≥ pd_min or d_min ≥ 999 → α + g·α·(pdt − dt)/dt -----------------


def test_condition2_paper():
    # moved away from the walls and 2 cm toward the target: α + α·0.02/2 = 1.01α
    assert r1(0.6, 0.5, 0.9, 2.0, 2.02) == approx(1.01 * ALPHA)
    # 2 cm away from the target: α + α·(−0.02)/2 = 0.99α
    assert r1(0.6, 0.5, 0.9, 2.0, 1.98) == approx(0.99 * ALPHA)
    # d_max plays no part in condition 2
    assert r1(0.6, 0.5, 999.0, 2.0, 2.02) == approx(1.01 * ALPHA)


def test_condition2_tuned():
    # α + 500·α·0.02/2 = α + 5α = 6α
    assert r1(0.6, 0.5, 0.9, 2.0, 2.02, **TUNED) == approx(6 * ALPHA)


@pytest.mark.parametrize(("settings", "gain"), [({}, 1.0), (TUNED, 500.0)])
def test_boundary_between_conditions_2_and_3(settings, gain):
    # d_min = pd_min meets condition 2 first (table order): α + g·α·0.01
    assert r1(0.5, 0.5, 0.9, 2.0, 2.02, **settings) == approx(ALPHA * (1 + gain * 0.01))
    # a hair closer than before: condition 3, −α·0.9/0.4999999 + g·α·0.01
    assert r1(0.4999999, 0.5, 0.9, 2.0, 2.02, **settings) == approx(
        ALPHA * (-0.9 / 0.4999999 + gain * 0.01)
    )


@pytest.mark.parametrize(("settings", "gain"), [({}, 1.0), (TUNED, 500.0)])
def test_nothing_detected_999(settings, gain):
    # nothing seen now (d_min = 999): condition 2, whatever was seen before
    for pd_min in (0.5, 999.0):
        assert r1(999.0, pd_min, 999.0, 2.0, 2.02, **settings) == approx(ALPHA * (1 + gain * 0.01))
    # the "or d_min ≥ 999" clause on its own (pd_min above 999 cannot come from a sonar)
    assert r1(999.0, 1500.0, 999.0, 2.0, 2.0, **settings) == approx(ALPHA)


# --- condition 3: d_min < pd_min → −α·d_max/d_min + g·α·(pdt − dt)/dt --------------------


def test_condition3_paper():
    # −α·0.8/0.4 + α·(1.98 − 2)/2 = −2α − 0.01α = −2.01α
    assert r1(0.4, 0.5, 0.8, 2.0, 1.98) == approx(-2.01 * ALPHA)
    # one central sonar sees nothing: d_max = 999 as written, −α·999/0.5 = −1998α
    assert r1(0.5, 0.6, 999.0, 2.0, 2.0) == approx(-1998 * ALPHA)
    # previously nothing seen (pd_min = 999), now a wall at 0.8 m: −α·999/0.8 = −1248.75α
    assert r1(0.8, 999.0, 999.0, 2.0, 2.0) == approx(-1248.75 * ALPHA)


def test_condition3_tuned():
    # d_max = 0.8 is under the cap: −α·0.8/0.4 + 500·α·(−0.02)/2 = −2α − 5α = −7α
    assert r1(0.4, 0.5, 0.8, 2.0, 1.98, **TUNED) == approx(-7 * ALPHA)
    # d_max = 999 capped at 1 m: −α·1/0.5 + 500·α·0.02/2 = −2α + 5α = 3α
    assert r1(0.5, 0.6, 999.0, 2.0, 2.02, **TUNED) == approx(3 * ALPHA)
    # previously nothing, now a wall at 0.8 m: still condition 3, −α·1/0.8 = −1.25α
    assert r1(0.8, 999.0, 999.0, 2.0, 2.0, **TUNED) == approx(-1.25 * ALPHA)


def test_each_tuned_setting_alone():
    assert r1(0.5, 0.6, 999.0, 2.0, 2.0, d_max_cap=1.0) == approx(-2 * ALPHA)
    assert r1(0.5, 0.6, 999.0, 2.0, 2.02, progress_gain=500.0) == approx(-1993 * ALPHA)


# --- guards ---------------------------------------------------------------------------------


@pytest.mark.parametrize("settings", [{}, TUNED])
def test_robot_exactly_at_target_is_finite(settings):
    gain = settings.get("progress_gain", 1.0)
    # dt = 0 is divided by the 1 mm floor: α + g·α·(0.01 − 0)/0.001 = α·(1 + 10g)
    reward = r1(0.6, 0.5, 0.9, 0.0, 0.01, **settings)
    assert math.isfinite(reward)
    assert reward == approx(ALPHA * (1 + 10 * gain))
    assert r1(0.6, 0.5, 0.9, 0.0, 0.0, **settings) == approx(ALPHA)


def test_bad_inputs_raise():
    with pytest.raises(ValueError, match="target"):
        r1(0.6, 0.5, 0.9, -1.0, 2.0)
    with pytest.raises(ValueError, match="numbers"):
        r1(math.nan, 0.5, 0.9, 2.0, 2.0)
    with pytest.raises(ValueError, match="d_max_cap"):
        R1Settings(d_max_cap=0.0)


# --- R0 ---------------------------------------------------------------------------------------


def test_r0():
    assert r0(True) == approx(-2 * ALPHA)
    assert r0(False) == approx(ALPHA)
    assert r0(True, alpha=0.5) == -1.0


# --- the callable rewards over a SensorStep -------------------------------------------------


def _sonar(central, others=0.05):
    readings = np.full(16, others)
    readings[[2, 3, 4, 5]] = central
    return readings


def _step(central, central_prev, *, dt=2.0, pdt=2.02, collision=False, success=False):
    return SensorStep(
        sonar_prev=_sonar(central_prev),
        sonar=_sonar(central),
        target_distance_prev=pdt,
        target_distance=dt,
        collision=collision,
        success=success,
    )


def test_r1_reward_reads_only_the_central_sonars():
    # the other 12 sonars read 0.05 m (< d_l) and must be ignored.
    # central now: d_min 0.4, d_max 0.8; before: pd_min 0.5 → condition 3:
    # −α·0.8/0.4 + α·(2.02 − 2)/2 = −1.99α
    step = _step([0.4, 0.8, 0.6, 0.7], [0.5, 0.9, 0.9, 0.9])
    assert R1Reward()(step) == approx(-1.99 * ALPHA)
    # tuned: −α·0.8/0.4 + 500·α·0.01 = 3α
    assert R1Reward(R1Settings.tuned())(step) == approx(3 * ALPHA)
    # paper, one central sonar sees nothing: d_max = 999 → −α·999/0.4 + 0.01α
    step = _step([0.4, 999.0, 0.6, 0.7], [0.5, 0.9, 0.9, 0.9])
    assert R1Reward(R1Settings.paper())(step) == approx(ALPHA * (-999 / 0.4 + 0.01))


def test_r1_reward_collision_flag_wins_over_sonars():
    # body contact the sonars cannot see: −2α although every central sonar reads 999
    step = _step([999.0] * 4, [999.0] * 4, collision=True)
    assert R1Reward()(step) == approx(-2 * ALPHA)
    assert R1Reward(R1Settings.tuned())(step) == approx(-2 * ALPHA)


def test_no_success_bonus():
    for reward in (R0Reward(), R1Reward(), R1Reward(R1Settings.tuned())):
        reached = _step([0.6] * 4, [0.5] * 4, dt=0.29, pdt=0.31, success=True)
        not_yet = _step([0.6] * 4, [0.5] * 4, dt=0.29, pdt=0.31, success=False)
        assert reward(reached) == reward(not_yet)


def test_the_success_bonus_is_added_on_the_step_that_reaches_the_target_only():
    # condition 2 (d_min 0.6 ≥ pd_min 0.5), tuned: α + 500 α (0.31 − 0.29)/0.29, then + 100 α
    settings = R1Settings(d_max_cap=1.0, progress_gain=500.0, success_bonus=100.0)
    reached = _step([0.6] * 4, [0.5] * 4, dt=0.29, pdt=0.31, success=True)
    not_yet = _step([0.6] * 4, [0.5] * 4, dt=0.29, pdt=0.31, success=False)
    without = ALPHA * (1 + 500 * 0.02 / 0.29)
    assert R1Reward(settings)(not_yet) == approx(without)
    assert R1Reward(settings)(reached) == approx(without + 100 * ALPHA)
    with pytest.raises(ValueError, match="success_bonus"):
        R1Settings(success_bonus=-1.0)


def test_condition3_within_the_approach_range_only():
    # tuned with condition 3 limited to readings below 0.8 m; dt 2.0, pdt 2.02
    settings = R1Settings(d_max_cap=1.0, progress_gain=500.0, approach_range_m=0.8)
    progress = 500 * ALPHA * 0.02 / 2.0
    # d_min 0.9 < pd_min 0.95, but 0.9 is beyond the range: condition 2, α + progress
    assert R1Reward(settings)(_step([0.9] * 4, [0.95] * 4)) == approx(ALPHA + progress)
    # without the range: condition 3, −α·0.9/0.9 + progress (d_max 0.9 as well)
    assert R1Reward(R1Settings.tuned())(_step([0.9] * 4, [0.95] * 4)) == approx(
        -ALPHA * 0.9 / 0.9 + progress)
    # a reading of exactly the range is out of it: condition 2
    assert R1Reward(settings)(_step([0.8] * 4, [0.95] * 4)) == approx(ALPHA + progress)
    # d_min 0.5 < 0.8 and < pd_min 0.6: condition 3 as before, −α·0.7/0.5 + progress
    within = _step([0.5, 0.7, 0.6, 0.6], [0.6] * 4)
    assert R1Reward(settings)(within) == approx(-ALPHA * 0.7 / 0.5 + progress)
    assert R1Reward(settings)(within) == R1Reward(R1Settings.tuned())(within)
    # condition 1 is untouched
    assert R1Reward(settings)(_step([0.1] * 4, [0.5] * 4)) == approx(-2 * ALPHA)
    with pytest.raises(ValueError, match="approach_range_m"):
        R1Settings(approach_range_m=0.0)


def test_r0_reward():
    assert R0Reward()(_step([0.6] * 4, [0.5] * 4, collision=True)) == approx(-2 * ALPHA)
    assert R0Reward(R0Settings(reward_unit=1.0))(_step([0.1] * 4, [0.5] * 4)) == 1.0


def test_make_reward():
    assert make_reward("r0") == R0Reward()
    assert make_reward("r1") == R1Reward(R1Settings.paper())
    assert make_reward("r1", d_max_cap=1.0, progress_gain=500.0) == R1Reward(R1Settings.tuned())
    assert make_reward("r0", reward_unit=2.0).settings.reward_unit == 2.0
    with pytest.raises(ValueError, match="r0, r1"):
        make_reward("r2")


def test_the_approach_range_is_a_setting_of_the_run_config():
    from evofql.learners.fql.config import TrainConfig
    from evofql.learners.fql.presets import preset_config

    config = preset_config("evofql", scenario="curve", seed=3)
    assert not {"approach_range_m", "progress_from"} & set(config.to_dict()["r1"])  # as before
    data = config.to_dict()
    ranged = TrainConfig.from_dict({**data, "r1": {**data["r1"], "approach_range_m": 0.8}})
    assert ranged.to_dict()["r1"]["approach_range_m"] == 0.8
    assert TrainConfig.from_dict(ranged.to_dict()) == ranged
    closest = TrainConfig.from_dict({**data, "r1": {**data["r1"], "progress_from": "closest"}})
    assert closest.reward_settings().progress_from == "closest"
    assert closest.to_dict()["r1"]["progress_from"] == "closest"
    assert ranged.reward_settings() == R1Settings(d_max_cap=1.0, progress_gain=500.0,
                                                  approach_range_m=0.8)


def _step_closest(dt, pdt, closest):
    step = _step([0.6] * 4, [0.5] * 4, dt=dt, pdt=pdt)  # condition 2 at every step here
    return SensorStep(**{**step.__dict__, "closest_distance_prev": closest})


def test_progress_from_the_closest_approach_pays_only_new_records():
    closest = R1Reward(R1Settings(d_max_cap=1.0, progress_gain=500.0, progress_from="closest"))
    previous = R1Reward(R1Settings.tuned())
    # a new closest approach: 1.98 below the attempt's 2.00; paid from 2.00, not from pdt 2.02
    assert closest(_step_closest(1.98, 2.02, 2.0)) == approx(ALPHA * (1 + 500 * 0.02 / 1.98))
    assert previous(_step_closest(1.98, 2.02, 2.0)) == approx(ALPHA * (1 + 500 * 0.04 / 1.98))
    # nearer than the step before, but not than the attempt's closest: no progress term
    assert closest(_step_closest(2.01, 2.02, 2.0)) == approx(ALPHA)
    # moving away: Table II's term charges it, the closest's does not
    assert closest(_step_closest(2.05, 2.02, 2.0)) == approx(ALPHA)
    assert previous(_step_closest(2.05, 2.02, 2.0)) == approx(ALPHA * (1 - 500 * 0.03 / 2.05))
    with pytest.raises(ValueError, match="closest_distance_prev"):
        closest(_step([0.6] * 4, [0.5] * 4))
    with pytest.raises(ValueError, match="progress_from must be one of previous, closest"):
        R1Settings(progress_from="best")


def test_the_env_hands_the_reward_the_attempts_closest_approach():
    from evofql.environment.navigation_env import NavigationEnv

    seen = []

    def reward(step):
        seen.append(step)
        return 0.0

    env = NavigationEnv("curve", reward=reward, time_limit_s=3.0)
    try:
        for _ in range(2):  # the second attempt starts again from its own start
            env.reset(seed=3)
            first = len(seen)
            done = False
            while not done:  # 1 s of a1 toward the target, then a4 backing away from it
                action = 0 if len(seen) - first < 10 else 3
                _, _, terminated, truncated, _ = env.step(action)
                done = terminated or truncated
            steps = seen[first:]
            assert steps[0].closest_distance_prev == steps[0].target_distance_prev
            for before, step in itertools.pairwise(steps):
                assert step.closest_distance_prev == min(before.closest_distance_prev,
                                                         before.target_distance)
            # backing away: the closest approach is not the distance before the step
            assert any(s.target_distance_prev > s.closest_distance_prev for s in steps)
    finally:
        env.close()


def test_the_progress_closest_ingredient_sets_only_the_progress_reference():
    from evofql.learners.fql.ingredients import with_ingredients
    from evofql.learners.fql.presets import preset_config

    config = preset_config("evofql", scenario="curve", seed=3)
    changed = with_ingredients(config, ["progress-closest"])
    assert changed.r1 == R1Settings(d_max_cap=1.0, progress_gain=500.0, progress_from="closest")
    assert changed.to_dict() | {"r1": config.to_dict()["r1"]} == config.to_dict()

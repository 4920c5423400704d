"""``evofql bench step``'s measurement: both clocks, nested parts, bare renders of the steps
paired block by block without changing the rollout."""

import numpy as np

from evofql.bench.step import CLOCKS, bare_render_seconds, block_ratios, measure, timed_rollout
from evofql.environment.navigation_env import NavigationEnv
from evofql.sim.mujoco_backend import mujoco


def test_every_step_is_timed_on_both_clocks_with_its_parts_inside_the_total():
    steps = 12
    by_clock = measure("curve", steps, seed=0, pair_every=5)
    assert tuple(by_clock) == CLOCKS
    for parts in by_clock.values():
        assert {len(seconds) for seconds in parts.values()} == {steps}
        assert np.all(parts["bare render"] > 0)
        # The env step and the perception are intervals inside the step-to-step total.
        assert np.all(parts["total"] >= parts["env step"] + parts["perception"] - 1e-9)
        np.testing.assert_allclose(parts["fql + loop"],
                                   parts["total"] - parts["env step"] - parts["perception"])


def test_the_pauses_for_bare_renders_leave_the_rollout_bit_for_bit_as_without_them():
    # The renders between steps must not reach the agent (a frame buffer shared with the
    # perception's previous frame would change the flow, the actions and so the states);
    # that the simulation itself is restored is the test below.
    paused = timed_rollout("curve", 12, seed=3, pair_every=4)
    at_the_end = timed_rollout("curve", 12, seed=3, pair_every=12)
    assert len(paused.states) == len(at_the_end.states) == 12
    for a, b in zip(paused.states, at_the_end.states, strict=True):
        np.testing.assert_array_equal(a, b)


def test_block_ratios_are_each_blocks_median_total_over_its_median_render():
    total = np.array([2.0, 4.0, 3.0, 9.0, 1.0])
    render = np.array([1.0, 1.0, 2.0, 3.0, 0.5])
    # Blocks of 2: medians 3/1, 6/2.5, 1/0.5.
    np.testing.assert_allclose(block_ratios(total, render, 2), [3.0, 2.4, 2.0])


def test_bare_renders_put_the_simulation_back_where_it_was():
    env = NavigationEnv("curve")
    env.reset(seed=0)
    backend = env.unwrapped.backend
    states = []
    for action in (0, 1, 2, 0):
        env.step(action)
        states.append(backend.data.qpos.copy())
    spec = mujoco.mjtState.mjSTATE_INTEGRATION
    before = np.empty(mujoco.mj_stateSize(backend.model, spec))
    mujoco.mj_getState(backend.model, backend.data, before, spec)
    sensors, frame = backend.data.sensordata.copy(), backend.camera_frame()
    # Rendered in reverse, the last render is of the first state, not of the current one.
    assert bare_render_seconds(backend, states[::-1]).shape == (4, 2)
    after = np.empty_like(before)
    mujoco.mj_getState(backend.model, backend.data, after, spec)
    np.testing.assert_array_equal(after, before)
    np.testing.assert_array_equal(backend.data.sensordata, sensors)
    np.testing.assert_array_equal(backend.camera_frame(), frame)
    env.close()


def test_the_command_writes_its_figures_for_the_speed_page(tmp_path):
    from evofql.cli import main
    from evofql.report.speed_markdown import speed_markdown

    assert main(["bench", "step", "--steps", "200", "--json", str(tmp_path / "step.json")]) == 0
    page = speed_markdown(tmp_path)
    assert "| perception |" in page and "| bare render |" in page and "4 blocks" in page

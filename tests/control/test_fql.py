"""FQL (Section II.C, eqs. (4)–(6)) against numbers worked out by hand."""

import json

import numpy as np
import pytest

from evofql.control.fuzzy_q import (
    FQLController,
    FQLSettings,
    choose_rule_actions,
    global_action,
    q_value,
    select_action,
    state_value,
    td_error,
    td_update,
)

# 3 rules × 4 actions. Row maxima: 2 (action 1), 3 (action 2), 4 (action 3).
Q = np.array(
    [
        [1.0, 2.0, 0.0, 0.0],
        [0.5, 0.0, 3.0, 0.0],
        [0.0, 0.0, 0.0, 4.0],
    ]
)
PHI = np.array([0.5, 0.3, 0.2])
CHOSEN = np.array([1, 0, 3])
PHI_NEXT = np.array([0.0, 0.6, 0.4])


def test_q_value():
    # Q(x, a) = 0.5·q[0,1] + 0.3·q[1,0] + 0.2·q[2,3] = 0.5·2 + 0.3·0.5 + 0.2·4 = 1.95
    assert q_value(Q, PHI, CHOSEN) == pytest.approx(1.95, abs=1e-15)


def test_state_value_is_phi_weighted_row_max():
    # V(x) = 0.5·2 + 0.3·3 + 0.2·4 = 2.7
    assert state_value(Q, PHI) == pytest.approx(2.7, abs=1e-15)
    # V(x′) = 0·2 + 0.6·3 + 0.4·4 = 3.4
    assert state_value(Q, PHI_NEXT) == pytest.approx(3.4, abs=1e-15)


def test_td_error_non_terminal_and_terminal():
    # ΔQ = r + γ V(x′) − Q(x, a) = 0.5 + 0.9·3.4 − 1.95 = 1.61
    delta = td_error(Q, PHI, CHOSEN, 0.5, PHI_NEXT, discount=0.9, terminal=False)
    assert delta == pytest.approx(1.61, abs=1e-14)
    # terminal: ΔQ = r − Q(x, a) = 0.5 − 1.95 = −1.45; phi_next is not needed
    assert td_error(Q, PHI, CHOSEN, 0.5, None, discount=0.9, terminal=True) == pytest.approx(
        -1.45, abs=1e-14
    )
    with pytest.raises(ValueError, match="phi_next"):
        td_error(Q, PHI, CHOSEN, 0.5, None, discount=0.9, terminal=False)


def test_td_update_non_terminal():
    # Δq(i, kᵢ) = ε·ΔQ·φᵢ with ε = 0.2, ΔQ = 1.61:
    #   q[0,1] = 2   + 0.2·1.61·0.5 = 2.161
    #   q[1,0] = 0.5 + 0.2·1.61·0.3 = 0.5966
    #   q[2,3] = 4   + 0.2·1.61·0.2 = 4.0644
    expected = Q.copy()
    expected[0, 1], expected[1, 0], expected[2, 3] = 2.161, 0.5966, 4.0644
    q_next = td_update(
        Q, PHI, CHOSEN, 0.5, PHI_NEXT, learning_rate=0.2, discount=0.9, terminal=False
    )
    np.testing.assert_allclose(q_next, expected, rtol=0, atol=1e-14)


def test_td_update_terminal_drops_next_value():
    # ΔQ = −1.45: q[0,1] = 2 − 0.145 = 1.855, q[1,0] = 0.5 − 0.087 = 0.413,
    # q[2,3] = 4 − 0.058 = 3.942; phi_next is ignored.
    expected = Q.copy()
    expected[0, 1], expected[1, 0], expected[2, 3] = 1.855, 0.413, 3.942
    for phi_next in (None, PHI_NEXT):
        q_next = td_update(Q, PHI, CHOSEN, 0.5, phi_next, terminal=True)
        np.testing.assert_allclose(q_next, expected, rtol=0, atol=1e-14)


def test_td_update_uses_value_from_table_before_update():
    # One rule, q = [1, 0], the same state again: V(x′) = 1 (before the update),
    # ΔQ = 0 + 0.9·1 − 1 = −0.1, q[0,0] = 1 + 0.2·(−0.1)·1 = 0.98.
    q = np.array([[1.0, 0.0]])
    phi = np.array([1.0])
    q_next = td_update(q, phi, np.array([0]), 0.0, phi, terminal=False)
    np.testing.assert_allclose(q_next, [[0.98, 0.0]], rtol=0, atol=1e-15)


def test_pure_functions_do_not_mutate_inputs():
    q, phi, chosen, phi_next = Q.copy(), PHI.copy(), CHOSEN.copy(), PHI_NEXT.copy()
    rng = np.random.default_rng(0)
    td_update(q, phi, chosen, 1.0, phi_next, terminal=False)
    select_action(q, phi, exploration=0.5, rng=rng)
    for before, after in ((Q, q), (PHI, phi), (CHOSEN, chosen), (PHI_NEXT, phi_next)):
        np.testing.assert_array_equal(before, after)


def test_only_chosen_entries_of_firing_rules_move():
    q_next = td_update(Q, PHI_NEXT, CHOSEN, 1.0, PHI, terminal=False)
    changed = q_next != Q
    # rule 0 has φ = 0: nothing moves; rules 1, 2 move only their chosen action.
    assert changed.sum() == 2 and changed[1, 0] and changed[2, 3]


def test_greedy_rule_actions_are_row_maxima():
    chosen = choose_rule_actions(Q, exploration=0.0, rng=np.random.default_rng(1))
    np.testing.assert_array_equal(chosen, [1, 2, 3])


def test_greedy_ties_are_broken_at_random():
    q = np.array([[1.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]])
    rng = np.random.default_rng(2)
    draws = np.array([choose_rule_actions(q, exploration=0.0, rng=rng) for _ in range(4000)])
    # row 0: only the two maxima, about half each
    assert set(draws[:, 0]) == {0, 1}
    assert np.mean(draws[:, 0] == 0) == pytest.approx(0.5, abs=0.04)
    # row 1: all four tie, about a quarter each
    np.testing.assert_allclose(np.bincount(draws[:, 1], minlength=4) / 4000, 0.25, atol=0.03)


def test_exploration_rate():
    # ε = 0.1 over 4 actions: a non-greedy action with probability 0.1 · 3/4 = 0.075
    q = np.tile([0.0, 1.0, 0.0, 0.0], (8, 1))
    rng = np.random.default_rng(3)
    draws = np.array([choose_rule_actions(q, exploration=0.1, rng=rng) for _ in range(5000)])
    assert np.mean(draws != 1) == pytest.approx(0.075, abs=0.006)
    # ε = 1: uniform over all four actions
    draws = np.array([choose_rule_actions(q, exploration=1.0, rng=rng) for _ in range(2000)])
    np.testing.assert_allclose(
        np.bincount(draws.ravel(), minlength=4) / draws.size, 0.25, atol=0.02
    )


def test_global_action_is_phi_weighted_vote():
    rng = np.random.default_rng(4)
    # votes: a1 = 0.3, a2 = 0.5, a4 = 0.2 → a2 (index 1)
    assert global_action(PHI, CHOSEN, num_actions=4, rng=rng) == 1
    # rules 0 and 2 both vote a4: 0.5 + 0.2 = 0.7 > 0.3 → a4 (index 3)
    assert global_action(PHI, np.array([3, 0, 3]), num_actions=4, rng=rng) == 3


def test_global_action_ties_are_broken_at_random():
    rng = np.random.default_rng(5)
    phi, chosen = np.array([0.5, 0.5]), np.array([0, 2])
    actions = [global_action(phi, chosen, num_actions=4, rng=rng) for _ in range(2000)]
    assert set(actions) == {0, 2}
    assert np.mean(np.array(actions) == 0) == pytest.approx(0.5, abs=0.05)


def test_shape_errors():
    with pytest.raises(ValueError, match="phi"):
        state_value(Q, np.array([1.0]))
    with pytest.raises(ValueError, match="chosen"):
        q_value(Q, PHI, np.array([0, 0, 4]))


def test_settings_validation():
    with pytest.raises(ValueError, match="exploration"):
        FQLSettings(exploration=1.5)
    with pytest.raises(ValueError, match="discount"):
        FQLSettings(discount=-0.1)


def test_controller_step_matches_pure_functions():
    settings = FQLSettings()
    controller = FQLController(3, 4, settings=settings, rng=np.random.default_rng(6), q=Q)
    twin = np.random.default_rng(6)
    action = controller.act(PHI)
    expected_action, chosen = select_action(Q, PHI, exploration=0.1, rng=twin)
    assert action == expected_action
    delta = controller.learn(0.5, PHI_NEXT, terminal=False)
    assert delta == td_error(Q, PHI, chosen, 0.5, PHI_NEXT, terminal=False)
    np.testing.assert_array_equal(
        controller.q, td_update(Q, PHI, chosen, 0.5, PHI_NEXT, terminal=False)
    )


def test_controller_starts_at_initial_q_and_keeps_a_copy():
    controller = FQLController(
        8, 4, settings=FQLSettings(initial_q=0.25), rng=np.random.default_rng(0)
    )
    np.testing.assert_array_equal(controller.q, np.full((8, 4), 0.25))
    q = np.zeros((8, 4))
    controller.set_q(q)
    q[0, 0] = 9.0
    assert controller.q[0, 0] == 0.0
    with pytest.raises(ValueError, match="shape"):
        controller.set_q(np.zeros((4, 8)))


def test_controller_enforces_act_learn_order():
    controller = FQLController(3, 4, settings=FQLSettings(), rng=np.random.default_rng(0))
    with pytest.raises(RuntimeError, match="learn"):
        controller.learn(0.0, PHI, terminal=False)
    controller.act(PHI)
    assert controller.awaiting_reward
    with pytest.raises(RuntimeError, match="act"):
        controller.act(PHI)
    controller.learn(1.0, None, terminal=True)
    assert not controller.awaiting_reward
    # an attempt cut off after act(): end_attempt() drops the step, the next act() works
    controller.act(PHI)
    q_end = controller.end_attempt()
    assert not controller.awaiting_reward
    np.testing.assert_array_equal(q_end, controller.q)
    controller.act(PHI)


def _run(controller, rng_phi, steps):
    actions = []
    for t in range(steps):
        phi = rng_phi.dirichlet(np.ones(3))
        actions.append(controller.act(phi))
        controller.learn(float(t % 3) - 1.0, rng_phi.dirichlet(np.ones(3)), terminal=False)
    return actions


def test_controller_state_round_trip_resumes_bit_for_bit():
    settings = FQLSettings(exploration=0.3)
    controller = FQLController(3, 4, settings=settings, rng=np.random.default_rng(7))
    phi_source = np.random.default_rng(8)
    _run(controller, phi_source, 50)
    controller.act(PHI)  # checkpoint mid-step, with a step awaiting its reward
    state = json.loads(json.dumps(controller.state_dict()))
    rng_state = controller.rng.bit_generator.state
    phi_state = phi_source.bit_generator.state

    resumed_rng = np.random.default_rng()
    resumed_rng.bit_generator.state = rng_state
    resumed = FQLController.from_state(state, rng=resumed_rng)
    assert resumed.settings == settings
    np.testing.assert_array_equal(resumed.q, controller.q)
    controller.learn(0.3, PHI_NEXT, terminal=False)
    resumed.learn(0.3, PHI_NEXT, terminal=False)

    resumed_phi = np.random.default_rng()
    resumed_phi.bit_generator.state = phi_state
    assert _run(controller, phi_source, 50) == _run(resumed, resumed_phi, 50)
    np.testing.assert_array_equal(resumed.q, controller.q)


def test_same_seed_same_learning():
    runs = []
    for _ in range(2):
        controller = FQLController(3, 4, settings=FQLSettings(), rng=np.random.default_rng(9))
        actions = _run(controller, np.random.default_rng(10), 100)
        runs.append((actions, controller.q))
    assert runs[0][0] == runs[1][0]
    np.testing.assert_array_equal(runs[0][1], runs[1][1])

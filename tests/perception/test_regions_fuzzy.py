"""Densities (eq. 3), memberships (Fig. 3) and firing strengths (Table I), by hand."""

import numpy as np
import pytest

from evofql.perception import (
    firing_strengths,
    memberships,
    region_densities,
    rule_labels,
    thin_membership,
)


def test_densities_of_strips_by_hand():
    flow = np.zeros((2, 4, 6))
    flow[0, :, 0:2] = 3.0  # left strip: |flow| = 3
    flow[0, :, 2:4] = 3.0  # centre: u = 3, v = 4 → 5
    flow[1, :, 2:4] = 4.0
    flow[1, :2, 4:6] = 2.0  # right: half the pixels 2 → mean 1
    np.testing.assert_allclose(region_densities(flow), [0.6, 1.0, 0.2])


def test_zero_flow_gives_zero_densities():
    densities = region_densities(np.zeros((2, 5, 9)), num_regions=5)
    assert densities.shape == (5,) and not np.any(densities)


def test_thin_membership_breakpoints():
    x = np.array([0.0, 0.55, 0.7, 0.85, 1.0])
    np.testing.assert_allclose(thin_membership(x), [1, 1, 0.5, 0, 0])
    np.testing.assert_allclose(thin_membership(x, shape="smooth"), [1, 1, 0.5, 0, 0])
    assert thin_membership(0.6, shape="smooth") > thin_membership(0.6)
    np.testing.assert_allclose(memberships([0.7, 0.8]), [[0.5, 0.5], [1 / 6, 5 / 6]])


def test_rule_order_is_table_one():
    assert rule_labels(3) == ["TTT", "TTD", "TDT", "TDD", "DTT", "DTD", "DDT", "DDD"]


def test_strengths_by_hand_product_and_min():
    # memberships: left T=1; centre T=0.5, D=0.5; right D=1
    strengths = firing_strengths([0.2, 0.7, 1.0])
    expected = np.zeros(8)
    expected[[1, 3]] = 0.5  # TTD, TDD
    np.testing.assert_allclose(strengths, expected)
    # left T=1/6 D=5/6 (0.8); centre T=0.5 D=0.5; right D=1 → α by min
    by_min = firing_strengths([0.8, 0.7, 1.0], t_norm="min")
    alpha = np.array([0, 1 / 6, 0, 1 / 6, 0, 0.5, 0, 0.5])
    np.testing.assert_allclose(by_min, alpha / alpha.sum())


def test_all_zero_densities_fire_the_all_thin_rule_and_any_n_works():
    for n in (1, 3, 5):
        strengths = firing_strengths(np.zeros(n))
        assert strengths.shape == (2**n,)
        assert strengths[0] == 1.0 and strengths.sum() == pytest.approx(1.0)
    strengths = firing_strengths(np.random.default_rng(0).random(5))
    assert strengths.sum() == pytest.approx(1.0) and (strengths >= 0).all()

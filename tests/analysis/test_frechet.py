import numpy as np
import pytest

from evofql.analysis.frechet import count_distinct, discrete_frechet, subsample


def test_parallel_lines_are_their_offset_apart():
    p = np.array([[0, 0], [1, 0], [2, 0]])
    assert discrete_frechet(p, np.add(p, (0, 1))) == pytest.approx(1.0)


def test_a_detour_costs_its_farthest_point():
    # (0.5, 3) must be coupled with (0, 0) or (1, 0): sqrt(0.5² + 3²) = 3.0414.
    p = np.array([[0, 0], [1, 0]])
    q = np.array([[0, 0], [0.5, 3], [1, 0]])
    assert discrete_frechet(p, q) == pytest.approx(np.hypot(0.5, 3))
    assert discrete_frechet(q, p) == pytest.approx(np.hypot(0.5, 3))


def test_direction_matters():
    # The same segment walked the other way: the ends must be coupled, 2 m apart.
    p = np.array([[0, 0], [2, 0]])
    assert discrete_frechet(p, p[::-1]) == pytest.approx(2.0)
    assert discrete_frechet(p, p) == 0.0


def test_uneven_sampling_of_one_curve_is_close():
    # Hand-worked: every vertex of the fine curve has a vertex of the coarse one within 0.25.
    coarse = np.array([[0, 0], [1, 0], [2, 0]])
    fine = np.array([[0, 0], [0.25, 0], [0.5, 0], [0.75, 0], [1, 0], [1.5, 0], [2, 0]])
    assert discrete_frechet(coarse, fine) == pytest.approx(0.5)


def test_count_distinct_is_greedy_with_threshold():
    base = np.column_stack([np.linspace(0, 3, 50), np.zeros(50)])
    curves = [base] + [np.add(base, (0, dy)) for dy in (0.2, 1.0, 0.9)]
    # 0.2 is within 0.5 of base; 1.0 is new; 0.9 is within 0.5 of 1.0.
    assert count_distinct(curves) == 2
    assert count_distinct(curves, threshold_m=0.05) == 4
    assert count_distinct([]) == 0


def test_subsample_keeps_ends_and_bounds_length():
    curve = np.column_stack([np.arange(1000.0), np.zeros(1000)])
    small = subsample(curve, 200)
    assert len(small) <= 200
    assert small[0, 0] == 0 and small[-1, 0] == 999

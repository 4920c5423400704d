"""The Kaplan–Meier estimate of the attempts to the first success, with censored runs."""

import numpy as np
import pytest

from evofql.analysis.statistics import first_success_km, kaplan_meier


def test_five_runs_two_never_succeed_by_hand():
    # first successes 3, 5, 5; two runs never succeed in a budget of 10 (censored at 10)
    km = first_success_km([3, 5, None, 5, None], budget=10)
    # t = 3: n = 5, d = 1 → S = 0.8;  t = 5: n = 4, d = 2 → S = 0.8 · 0.5 = 0.4
    assert km.times == (3.0, 5.0)
    assert km.survival == pytest.approx((0.8, 0.4))
    assert (km.num_runs, km.num_events) == (5, 3)
    # Greenwood: 1/(5·4) = 0.05, then + 2/(4·2) = 0.3
    # t = 3: se = √0.05 / |ln 0.8| = 0.223607 / 0.223144 = 1.002075, z·se = 1.963996
    #   lower = 0.8^e^1.963996 = 0.8^7.12748 = 0.20385, upper = 0.8^0.140302 = 0.96918
    # t = 5: se = √0.3 / |ln 0.4| = 0.547723 / 0.916291 = 0.597761, z·se = 1.171587
    #   lower = 0.4^3.22716 = 0.05197, upper = 0.4^0.309871 = 0.75281
    assert km.lower == pytest.approx((0.20385, 0.05197), abs=5e-5)
    assert km.upper == pytest.approx((0.96918, 0.75281), abs=5e-5)
    # median: first S ≤ 0.5 → 5; its interval: lower bound first ≤ 0.5 at 3, the upper
    # bound never reaches 0.5 within the budget → not reached (None)
    assert km.median == 5.0
    assert km.median_interval == (3.0, None)


def test_a_censored_run_is_not_left_out():
    # Table III's median over the seeds that succeeded would say 2 for both; the estimate
    # that keeps the failures says more than half never succeeded: no median within 50
    km = first_success_km([2, None, None], budget=50)
    assert km.survival == pytest.approx((2 / 3,))
    assert km.median is None
    assert first_success_km([2, 2, 4], budget=50).median == 2.0


def test_every_run_succeeds():
    # t = 1: n = 4, d = 1 → 0.75; t = 2: n = 3, d = 2 → 0.25; t = 6: n = 1, d = 1 → 0
    km = first_success_km([2, 6, 1, 2], budget=50)
    assert km.survival == pytest.approx((0.75, 0.25, 0.0))
    assert km.median == 2.0
    assert (km.lower[-1], km.upper[-1]) == (0.0, 0.0)
    low, high = km.median_interval
    # upper bound at t = 2: G = 1/(4·3) + 2/(3·1) = 0.75, se = √0.75 / ln 4 = 0.624706,
    # 0.25^e^(−1.224401) = 0.25^0.293938 = 0.66533 > 0.5, so the upper limit is t = 6
    assert km.upper[1] == pytest.approx(0.66533, abs=5e-5)
    assert low == 1.0 and high == 6.0


def test_a_censoring_before_an_event_time_leaves_the_risk_set():
    # general censoring: a run stopped at attempt 2 without success is at risk at 1 only
    # t = 1: n = 3, d = 1 → 2/3; t = 3: n = 1 (the run censored at 2 has left), d = 1 → 0
    km = kaplan_meier([1, 2, 3], [True, False, True])
    assert km.survival == pytest.approx((2 / 3, 0.0))


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match="at least one run"):
        kaplan_meier([], [])
    with pytest.raises(ValueError, match="one length"):
        kaplan_meier([1, 2], [True])


def test_a_survival_of_exactly_one_half_is_the_median_despite_rounding():
    # 10 runs: t = 2: 10 at risk, 2 events → 0.8; t = 3: 8, 1 → 0.7; t = 5: 7, 2 → 0.5,
    # which the product 0.8 · 7/8 · 5/7 rounds to 0.5000000000000001
    km = first_success_km([3, 5, None, 5, None, 12, 7, None, 2, 2], budget=20)
    assert km.survival[2] == pytest.approx(0.5)
    assert km.median == 5.0


def test_the_estimate_and_its_bounds_agree_with_scipy():
    stats = pytest.importorskip("scipy.stats", reason="scipy is not installed")
    firsts = [3, 5, None, 5, None, 12, 7, None, 2, 2]
    km = first_success_km(firsts, budget=20)
    data = stats.CensoredData(uncensored=[f for f in firsts if f is not None],
                              right=[20 for f in firsts if f is None])
    sf = stats.ecdf(data).sf
    interval = sf.confidence_interval(method="log-log")
    events = len(km.times)  # scipy adds the censoring time 20 at the end
    np.testing.assert_allclose(sf.quantiles[:events], km.times)
    np.testing.assert_allclose(sf.probabilities[:events], km.survival)
    np.testing.assert_allclose(interval.low.probabilities[:events], km.lower)
    np.testing.assert_allclose(interval.high.probabilities[:events], km.upper)

"""The two-sample tests of the claims: log-rank (hand-worked), Mann–Whitney, Holm, power."""

import math

import numpy as np
import pytest
from scipy import stats

from evofql.analysis.statistics import (
    detectable_hazard_ratio,
    detectable_paired_rank_biserial,
    detectable_rank_biserial,
    events_needed,
    first_success_km,
    holm_adjusted,
    logrank_test,
    mann_whitney_test,
    pairs_needed_rank_biserial,
    restricted_mean,
    runs_needed_rank_biserial,
    wilcoxon_signed_rank_test,
)

ALPHA, POWER = 0.05, 0.8


def test_logrank_matches_a_hand_worked_example():
    # a: first successes at 1 and 2; b: one at 3, one run without (censored at 3).
    # t=1: 4 at risk (2 of a), O-E = 1 - 2/4, V = 1/4; t=2: 3 at risk (1 of a),
    # O-E += 1 - 1/3, V += 2/9; t=3: no run of a at risk. O-E = 7/6, V = 17/36.
    result = logrank_test([1, 2], 3, [3, None], 3)
    assert result.statistic == pytest.approx(7 / math.sqrt(17))
    assert result.p_value == pytest.approx(2 * stats.norm.sf(7 / math.sqrt(17)))
    assert result.hazard_ratio == pytest.approx(math.exp((7 / 6) / (17 / 36)))
    assert result.rmst_difference == pytest.approx(1.5 - 3.0)  # areas under the two S
    assert (result.num_events, result.n) == (3, (2, 2))
    swapped = logrank_test([3, None], 3, [1, 2], 3)
    assert swapped.statistic == pytest.approx(-result.statistic)
    assert swapped.hazard_ratio == pytest.approx(1 / result.hazard_ratio)


def test_logrank_without_any_success_has_nothing_to_compare():
    result = logrank_test([None, None], 50, [None], 50)
    assert (result.statistic, result.p_value, result.hazard_ratio) == (0.0, 1.0, None)
    assert result.rmst_difference == 0.0 and result.num_events == 0


def test_logrank_censors_each_cell_at_its_own_budget():
    # b's run without a success had 10 attempts only: it leaves the risk set after 10,
    # so a's success at 20 is compared with a's run alone.
    short = logrank_test([5, 20], 50, [None, 8], 10)
    long = logrank_test([5, 20], 50, [None, 8], 50)
    assert short.p_value != long.p_value
    assert short.rmst_difference == pytest.approx(
        restricted_mean(first_success_km([5, 20], 50), 10)
        - restricted_mean(first_success_km([None, 8], 10), 10))


def test_restricted_mean_is_the_mean_of_min_t_and_horizon_without_censoring():
    firsts = [3, 7, 12, 40]
    for horizon in (5, 10, 50):
        expected = np.mean([min(f, horizon) for f in firsts])
        assert restricted_mean(first_success_km(firsts, 50), horizon) == pytest.approx(expected)


def test_mann_whitney_counts_pairs_and_gives_the_rank_biserial_correlation():
    result = mann_whitney_test([0, 3, 4, 5], [0, 0, 1, 2])
    # 3, 4 and 5 beat all four; a's 0 ties two of b's: U = 12 + 1.
    assert result.statistic == 13.0
    assert result.rank_biserial == pytest.approx(2 * 13 / 16 - 1)
    assert result.p_value == pytest.approx(
        stats.mannwhitneyu([0, 3, 4, 5], [0, 0, 1, 2]).pvalue)
    assert mann_whitney_test([0, 0, 1, 2], [0, 3, 4, 5]).rank_biserial == pytest.approx(-0.625)
    tied = mann_whitney_test([2, 2], [2, 2, 2])
    assert (tied.p_value, tied.rank_biserial) == (1.0, 0.0)
    exact = mann_whitney_test([5, 6, 7], [1, 2, 3])  # complete separation, 3 vs 3
    assert exact.rank_biserial == 1.0 and exact.p_value == pytest.approx(2 / 20)


def test_wilcoxon_drops_equal_pairs_and_gives_the_matched_pairs_rank_biserial():
    # Differences 3, 0, -1, 2, 0, 4: zeros dropped; |d| ranks 3 -> 3, 1 -> 1, 2 -> 2, 4 -> 4.
    result = wilcoxon_signed_rank_test([3, 1, 0, 4, 2, 5], [0, 1, 1, 2, 2, 1])
    assert result.paired and result.n == (6, 6)
    assert result.statistic == 9.0  # W+ = 3 + 2 + 4; W- = 1
    assert result.rank_biserial == pytest.approx((9 - 1) / 10)
    assert result.p_value == pytest.approx(stats.wilcoxon([3, -1, 2, 4]).pvalue)
    same = wilcoxon_signed_rank_test([2, 0, 1], [2, 0, 1])
    assert (same.p_value, same.rank_biserial) == (1.0, 0.0)
    # Six pairs all the same way: the exact two-sided p of the sign pattern, 2 / 2**6.
    assert wilcoxon_signed_rank_test([1] * 6, [0] * 6).p_value == pytest.approx(2 / 64)
    with pytest.raises(ValueError, match="same seeds"):
        wilcoxon_signed_rank_test([1, 2], [1])


def test_paired_power_round_trip_for_large_samples():
    r = detectable_paired_rank_biserial(400, alpha=ALPHA, power=POWER)
    assert 0 < r < 1
    assert pairs_needed_rank_biserial(r, alpha=ALPHA, power=POWER) == pytest.approx(400, rel=0.01)
    assert detectable_paired_rank_biserial(3, alpha=ALPHA, power=POWER) > 1
    assert pairs_needed_rank_biserial(0.0, alpha=ALPHA, power=POWER) is None


def test_holm_adjustment_by_hand():
    assert holm_adjusted([0.01, 0.04, 0.03]) == pytest.approx([0.03, 0.06, 0.06])
    assert holm_adjusted([0.5, 0.9]) == pytest.approx([1.0, 1.0])
    assert holm_adjusted([]) == []


def test_schoenfeld_power_textbook_value_and_round_trip():
    # A hazard ratio of 2 at alpha 0.05, power 0.8: about 65 events (Schoenfeld 1983).
    assert events_needed(2.0, alpha=ALPHA, power=POWER) == pytest.approx(65.3, abs=0.1)
    assert events_needed(0.5, alpha=ALPHA, power=POWER) == pytest.approx(65.3, abs=0.1)
    ratio = detectable_hazard_ratio(30, alpha=ALPHA, power=POWER)
    assert events_needed(ratio, alpha=ALPHA, power=POWER) == pytest.approx(30)
    assert detectable_hazard_ratio(0, alpha=ALPHA, power=POWER) is None
    assert events_needed(1.0, alpha=ALPHA, power=POWER) is None


def test_noether_power_round_trip():
    r = detectable_rank_biserial(10, 10, alpha=ALPHA, power=POWER)
    assert 0 < r < 1
    assert runs_needed_rank_biserial(r, alpha=ALPHA, power=POWER) == pytest.approx(10)
    assert detectable_rank_biserial(40, 40, alpha=ALPHA, power=POWER) == pytest.approx(r / 2)
    assert runs_needed_rank_biserial(0.0, alpha=ALPHA, power=POWER) is None


def test_empty_cells_are_refused():
    with pytest.raises(ValueError, match="at least one run"):
        logrank_test([], 5, [1], 5)
    with pytest.raises(ValueError, match="at least one run"):
        mann_whitney_test([1], [])

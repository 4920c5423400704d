"""The benchmark's intervals: Wilson's against values computed by hand, the cluster bootstrap
seeded, resampling whole layouts, around its point estimate; the cells from episodes."""

import numpy as np
import pytest

from evofql.analysis.benchmark import (
    MIN_SUCCESSES_FOR_INTERVAL,
    LayoutEpisodes,
    benchmark_cell,
    layout_episodes,
)
from evofql.analysis.intervals import cluster_bootstrap_interval, wilson_interval
from evofql.experiments.benchmark_plan import BenchmarkLayout, baseline_subject


@pytest.mark.parametrize(("successes", "n", "low", "high"), [
    # (p̂ + z²/2n ± z √(p̂(1 − p̂)/n + z²/4n²)) / (1 + z²/n), z = 1.959964, by hand
    (0, 10, 0.0, 0.277533),
    (5, 10, 0.236593, 0.763407),
    (10, 10, 0.722467, 1.0),
    (1, 4, 0.045587, 0.699358),
])
def test_wilson_matches_the_values_by_hand(successes, n, low, high):
    assert wilson_interval(successes, n) == pytest.approx((low, high), abs=1e-6)


@pytest.mark.parametrize(("successes", "n", "low", "high"), [
    (81, 263, 0.2553, 0.3662), (15, 148, 0.0624, 0.1605), (0, 20, 0.0, 0.1611),
    (1, 29, 0.0061, 0.1718)])
def test_wilson_matches_newcombes_published_examples(successes, n, low, high):
    """Newcombe, "Two-sided confidence intervals for the single proportion: comparison of
    seven methods", Statistics in Medicine 17, 1998: the score method's intervals of his
    examples, to the four decimals printed there."""
    assert wilson_interval(successes, n) == pytest.approx((low, high), abs=5e-5)


def test_wilson_is_within_zero_and_one_and_refuses_nonsense():
    for n in (1, 2, 7, 200):
        for k in range(n + 1):
            low, high = wilson_interval(k, n)
            assert 0.0 <= low <= k / n <= high <= 1.0
    with pytest.raises(ValueError, match="0 <= successes <= n"):
        wilson_interval(3, 2)
    with pytest.raises(ValueError, match="n >= 1"):
        wilson_interval(0, 0)


def _mean(values):
    return float(values.mean())


def test_the_cluster_bootstrap_is_seeded_and_covers_its_estimate():
    rng = np.random.default_rng(7)
    clusters = [rng.uniform(0, 1, size=2) for _ in range(40)]
    interval = cluster_bootstrap_interval(clusters, _mean)
    assert interval == cluster_bootstrap_interval(clusters, _mean)  # the same every time
    assert interval != cluster_bootstrap_interval(clusters, _mean, seed=1)
    low, high = interval
    estimate = float(np.concatenate(clusters).mean())
    assert low < estimate < high
    assert 0.05 < high - low < 0.3  # about ± 2 standard errors of 80 uniform draws


def test_the_cluster_bootstrap_draws_whole_clusters():
    """Two layouts, one all failures, one all successes: a resample is 0, ½ or 1, never a mix
    of episodes within a layout, so the 95 % interval is [0, 1]; drawn by episode, eight
    values would give a narrower one."""
    assert cluster_bootstrap_interval([[0.0] * 4, [1.0] * 4], _mean) == (0.0, 1.0)
    assert cluster_bootstrap_interval([[0.5, 0.5]], _mean) == (0.5, 0.5)


def test_an_undefined_statistic_leaves_its_resamples_out():
    def median(values):
        return float(np.median(values)) if len(values) else None

    assert cluster_bootstrap_interval([[], []], median) is None
    low, high = cluster_bootstrap_interval([[], [10.0], [20.0]], median)
    assert 10.0 <= low <= high <= 20.0


def _layout(index):
    return BenchmarkLayout(f"corridor-{index}", "corridor", "corridor", index)


def test_a_cell_counts_rates_spl_and_the_median_time():
    rows = [  # layout 1: a success on the shortest path and a collision
        [{"outcome": "success", "sim_time_s": "20", "path_length_m": "4",
          "shortest_path_m": "4"},
         {"outcome": "collision", "sim_time_s": "5", "path_length_m": "1",
          "shortest_path_m": "4"}],
        # layout 2: a success on a path twice the shortest, and a timeout
        [{"outcome": "success", "sim_time_s": "40", "path_length_m": "6",
          "shortest_path_m": "3"},
         {"outcome": "timeout", "sim_time_s": "120", "path_length_m": "2",
          "shortest_path_m": "inf"}]]
    layouts = [layout_episodes(_layout(i), r) for i, r in enumerate(rows)]
    assert layouts[1].spl_terms == (0.5, 0.0)
    cell = benchmark_cell(baseline_subject("forward"), "corridor", layouts)
    assert (cell.num_layouts, cell.num_episodes) == (2, 4)
    assert (cell.success.count, cell.collision.count, cell.timeout.count) == (2, 1, 1)
    assert cell.success.rate == 0.5
    assert (cell.success.low, cell.success.high) == wilson_interval(2, 4)
    assert cell.spl == pytest.approx((1.0 + 0 + 0.5 + 0) / 4)
    assert cell.spl_interval[0] <= cell.spl <= cell.spl_interval[1]
    assert cell.median_time_s == 30.0
    assert cell.time_interval is None  # 2 successes: too few for an interval


def test_enough_successes_get_an_interval_of_their_median_time():
    layouts = [LayoutEpisodes(_layout(i), ("success", "success"), (1.0, 1.0),
                              (10.0 + i, 11.0 + i)) for i in range(MIN_SUCCESSES_FOR_INTERVAL)]
    cell = benchmark_cell(baseline_subject("forward"), "corridor", layouts)
    low, high = cell.time_interval
    assert low <= cell.median_time_s <= high
    assert cell.success.rate == 1.0 and cell.success.high == 1.0

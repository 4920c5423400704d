"""Statistics of a table cell over seeds (Section IV, Tables III–V).

- :func:`first_success`: the attempt of a run's first success within its budget (Table III's
  measure; scenario 3: the first attempt within 10 % of the initial distance, the ``maze``
  scenario's own success rule, already decided by the run's ``outcome`` column);
- :func:`bootstrap_median_interval`: the percentile bootstrap 95 % interval of the median:
  :data:`BOOTSTRAP_RESAMPLES` resamples of the seeds with replacement, from
  ``numpy.random.default_rng(BOOTSTRAP_SEED)``, so the same runs always give the same table;
- :class:`CellStats`: one statistic of one cell over the seeds whose run finished (Table IV);
- :class:`AttemptsCell`: a Table III / V cell, attempts to the first success of each finished
  run, shown as the Kaplan–Meier median and interval with the runs censored at the budget;
- :func:`kaplan_meier`: the Kaplan–Meier estimate of the attempts to the first success, with
  the runs that never succeed censored at their budget (not left out, as Table III's median
  over the seeds that succeeded does), its median and the median's 95 % interval
  (:class:`KaplanMeier`);
- :func:`logrank_test`: two cells' attempts to the first success compared by the log-rank
  test (:func:`scipy.stats.logrank` on :class:`scipy.stats.CensoredData`), with Peto's hazard
  ratio and the difference of the restricted mean survival times as effect sizes
  (:class:`SurvivalComparison`);
- :func:`mann_whitney_test`: two cells' successes within the budget compared by the
  Mann–Whitney U test (:func:`scipy.stats.mannwhitneyu`), with the rank-biserial correlation
  as effect size (:class:`CountComparison`);
- :func:`holm_adjusted`: Holm's step-down adjustment of several p-values;
- the power of both tests at a given sample size, from the normal approximations (Schoenfeld
  for the log-rank test, Noether for the Mann–Whitney test): the smallest effect detectable
  and the sample needed for an observed one.

Statistics over seeds that do not depend on how a table is laid out belong here.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy import stats

BOOTSTRAP_RESAMPLES = 2000
BOOTSTRAP_SEED = 0


def bootstrap_median_interval(values: Sequence[float], *, resamples: int = BOOTSTRAP_RESAMPLES,
                              seed: int = BOOTSTRAP_SEED) -> tuple[float, float]:
    """Percentile bootstrap 95 % interval of the median of ``values``.

    Parameters
    ----------
    values : sequence of float
        One number per seed; not empty.
    resamples : int
        Bootstrap resamples of ``values`` with replacement.
    seed : int
        Seed of the resampling generator.

    Returns
    -------
    (float, float)
        The 2.5th and 97.5th percentiles of the resampled medians.
    """
    data = np.asarray(values, dtype=float)
    rng = np.random.default_rng(seed)
    medians = np.median(rng.choice(data, size=(resamples, len(data)), replace=True), axis=1)
    low, high = np.percentile(medians, [2.5, 97.5])
    return float(low), float(high)


def first_success(rows: Sequence[dict[str, str]], budget: int) -> int | None:
    """1-based attempt of the first success among the first ``budget`` rows of a run's
    ``attempts.csv``; None when none succeeded."""
    for row in rows[:budget]:
        if row["outcome"] == "success":
            return int(row["attempt"])
    return None


def successes_within(rows: Sequence[dict[str, str]], budget: int) -> int:
    """Successful attempts among the first ``budget`` rows of a run's ``attempts.csv``."""
    return sum(row["outcome"] == "success" for row in rows[:budget])


@dataclass(frozen=True)
class CellStats:
    """One count per finished seed of one cell (Table IV: solutions per run)."""

    values: tuple[float, ...]
    """One number per finished seed, zero included."""
    seeds: int
    """Seeds whose run finished."""
    succeeded: int
    """Seeds that reached at least one solution within the budget."""
    run_seeds: tuple[int, ...] = ()
    """The root seed of the run of each of :attr:`values` (where the cell knows them): what
    pairs two cells whose runs share their seeds (:func:`wilcoxon_signed_rank_test`)."""

    @property
    def median(self) -> float | None:
        return float(np.median(self.values)) if self.values else None

    @property
    def interval(self) -> tuple[float, float] | None:
        return bootstrap_median_interval(self.values) if self.values else None

    @property
    def share(self) -> float | None:
        """The share of finished seeds that succeeded; None without finished seeds."""
        return self.succeeded / self.seeds if self.seeds else None

    def text(self) -> str:
        """``2 [0, 5] 3/5`` (median [95 % interval], seeds succeeded / seeds), or
        ``no runs``."""
        if self.median is None:
            return "no runs"
        low, high = self.interval
        return (f"{_number(self.median)} [{_number(low)}, {_number(high)}] "
                f"{self.succeeded}/{self.seeds}")


def _number(value: float) -> str:
    return f"{value:.0f}" if float(value).is_integer() else f"{value:.1f}"


Z_95 = 1.959963984540054
"""The standard normal quantile of a two-sided 95 % interval."""
HALF_TOLERANCE = 1e-9
"""How far above 0.5 a product of (1 − d/n) may round and still count as 0.5 (0.8 · 0.875 ·
(5/7) · … is 0.5000000000000001 in floating point)."""


@dataclass(frozen=True)
class KaplanMeier:
    """The Kaplan–Meier estimate of a survival function S(t) = P(T > t), here the share of
    runs that have not yet succeeded after attempt t, with log-log 95 % pointwise bounds.

    S is a step function: 1 before the first event time, ``survival[i]`` from
    ``times[i]`` until the next one.
    """

    times: tuple[float, ...]
    """The distinct times at which an event happened, increasing."""
    survival: tuple[float, ...]
    """S at and after each of ``times``: the product of (1 − d/n) over the times so far."""
    lower: tuple[float, ...]
    """The pointwise 95 % lower bound of S at each of ``times`` (log-log, Greenwood)."""
    upper: tuple[float, ...]
    """The pointwise 95 % upper bound."""
    num_runs: int
    num_events: int

    def _first_time_at_or_below_half(self, curve: Sequence[float]) -> float | None:
        for time, value in zip(self.times, curve, strict=True):
            if value <= 0.5 + HALF_TOLERANCE:
                return time
        return None

    @property
    def median(self) -> float | None:
        """The smallest time at which S ≤ 0.5 (where S is exactly 0.5 over an interval, its
        start: no midpoint rule); None when S stays above 0.5 (more than half the runs
        never had the event: the median lies beyond the last follow-up)."""
        return self._first_time_at_or_below_half(self.survival)

    @property
    def median_interval(self) -> tuple[float | None, float | None]:
        """The 95 % interval of the median (Brookmeyer–Crowley, as R's ``survfit``): the
        first times at which the lower and the upper pointwise bound reach 0.5; None where a
        bound never does (not reached within the follow-up)."""
        return (self._first_time_at_or_below_half(self.lower),
                self._first_time_at_or_below_half(self.upper))


def kaplan_meier(times: Sequence[float], observed: Sequence[bool], *,
                 z: float = Z_95) -> KaplanMeier:
    """Kaplan–Meier estimate from ``times`` and whether each was an event or a censoring.

    At each distinct event time t with n runs at risk (time ≥ t; a run censored at t still
    counts, events before censorings) and d events: S(t) = S(t⁻)·(1 − d/n). Greenwood's sum
    G(t) = Σ d/(n(n − d)) over the event times so far gives the log-log interval
    S^exp(±z·√G / |ln S|) (lower with +). Where S = 0 both bounds are 0.

    Parameters
    ----------
    times : sequence of float
        Per run: the time of its event, or of its censoring.
    observed : sequence of bool
        Per run: True for an event (a first success), False for a censoring (no success
        within the budget, the time being the budget).
    z : float
        Normal quantile of the interval.

    Returns
    -------
    KaplanMeier
    """
    t = np.asarray(times, dtype=float)
    event = np.asarray(observed, dtype=bool)
    if t.shape != event.shape or t.ndim != 1:
        raise ValueError(f"times and observed must be two sequences of one length, got "
                         f"{t.shape} and {event.shape}")
    if len(t) == 0:
        raise ValueError("kaplan_meier needs at least one run")
    event_times, survival, lower, upper = [], [], [], []
    s, greenwood = 1.0, 0.0
    for time in np.unique(t[event]):
        at_risk = int(np.sum(t >= time))
        events = int(np.sum((t == time) & event))
        s *= 1.0 - events / at_risk
        if events < at_risk:
            greenwood += events / (at_risk * (at_risk - events))
        event_times.append(float(time))
        survival.append(s)
        if s == 0.0:
            lower.append(0.0)
            upper.append(0.0)
        else:
            half_width = z * math.sqrt(greenwood) / abs(math.log(s))
            lower.append(s ** math.exp(half_width))
            upper.append(s ** math.exp(-half_width))
    return KaplanMeier(tuple(event_times), tuple(survival), tuple(lower), tuple(upper),
                       num_runs=len(t), num_events=int(event.sum()))


@dataclass(frozen=True)
class AttemptsCell:
    """A Table III / V cell: the attempts to the first success of each finished run."""

    first_successes: tuple[int | None, ...]
    """Per finished run: the attempt of its first success within the budget, None if none
    (a censored observation: the run had ``budget`` attempts and no success)."""
    budget: int
    """The attempts each run had."""

    @property
    def seeds(self) -> int:
        """Seeds whose run finished."""
        return len(self.first_successes)

    @property
    def succeeded(self) -> int:
        """Seeds with a success within the budget."""
        return sum(first is not None for first in self.first_successes)

    @property
    def km(self) -> KaplanMeier | None:
        """:func:`first_success_km` of the cell; None without finished runs."""
        return first_success_km(self.first_successes, self.budget) if self.seeds else None

    def text(self) -> str:
        """``12 [8, > 50] 7/10``: the KM median [95 % interval] of the attempts to the first
        success, ``> B`` where it is not reached within the budget B, then seeds succeeded /
        seeds; ``no runs`` without a finished run."""
        if not self.seeds:
            return "no runs"
        low, high = self.km.median_interval
        return (f"{self.attempts_text(self.km.median)} [{self.attempts_text(low)}, "
                f"{self.attempts_text(high)}] {self.succeeded}/{self.seeds}")

    def attempts_text(self, value: float | None) -> str:
        """A KM median or bound: the attempt, or ``> B`` when not reached within B."""
        return f"> {self.budget}" if value is None else _number(value)


def first_success_km(first_successes: Sequence[int | None], budget: int) -> KaplanMeier:
    """:func:`kaplan_meier` of attempts to the first success over runs: a run that never
    succeeded (None) is censored at ``budget``, the number of attempts it had."""
    times = [budget if first is None else first for first in first_successes]
    return kaplan_meier(times, [first is not None for first in first_successes])


def restricted_mean(km: KaplanMeier, horizon: float) -> float:
    """The restricted mean survival time: the area under S from 0 to ``horizon``, E[min(T,
    horizon)], here the mean attempt of the first success with a run that has none by
    ``horizon`` counting ``horizon``."""
    area, last_time, last_s = 0.0, 0.0, 1.0
    for time, s in zip(km.times, km.survival, strict=True):
        if time >= horizon:
            break
        area += last_s * (time - last_time)
        last_time, last_s = time, s
    return area + last_s * (horizon - last_time)


@dataclass(frozen=True)
class SurvivalComparison:
    """The log-rank test of two cells' attempts to the first success (runs without a success
    censored at their budget), ``a`` against ``b``."""

    statistic: float
    """(O − E)/√V for ``a``: observed minus expected first successes over the log-rank
    variance; positive when ``a`` succeeds sooner. 0 when no run of either succeeded."""
    p_value: float
    """Two-sided; 1 when no run of either succeeded (nothing to compare)."""
    hazard_ratio: float | None
    """Peto's estimate exp((O − E)/V) of ``a``'s rate of first successes over ``b``'s: > 1
    when ``a`` succeeds sooner; None when no run succeeded."""
    rmst_difference: float
    """``a``'s restricted mean attempts before the first success minus ``b``'s, both
    restricted to the smaller budget (:func:`restricted_mean`): < 0 when ``a`` is faster."""
    num_events: int
    """First successes in both cells together (what the log-rank test's power rests on)."""
    n: tuple[int, int]
    """Runs of ``a`` and of ``b``."""


def logrank_test(first_a: Sequence[int | None], budget_a: int,
                 first_b: Sequence[int | None], budget_b: int) -> SurvivalComparison:
    """Compare two cells' attempts to the first success with the log-rank test.

    Parameters
    ----------
    first_a, first_b : sequence of int or None
        Per finished run: the attempt of its first success, None when it had none within its
        budget (then censored at the budget). Neither may be empty.
    budget_a, budget_b : int
        The attempts each run of the cell had.

    Returns
    -------
    SurvivalComparison
    """
    if not first_a or not first_b:
        raise ValueError("logrank_test needs at least one run in each cell")
    times_a = np.array([budget_a if f is None else f for f in first_a], dtype=float)
    times_b = np.array([budget_b if f is None else f for f in first_b], dtype=float)
    event_a = np.array([f is not None for f in first_a])
    event_b = np.array([f is not None for f in first_b])
    horizon = min(budget_a, budget_b)
    rmst = (restricted_mean(first_success_km(first_a, budget_a), horizon)
            - restricted_mean(first_success_km(first_b, budget_b), horizon))
    observed_minus_expected, variance = _logrank_sums(times_a, event_a, times_b, event_b)
    events = int(event_a.sum() + event_b.sum())
    n = (len(first_a), len(first_b))
    if variance == 0.0:  # no first success in either cell, or only at one shared time
        return SurvivalComparison(0.0, 1.0, None if events == 0 else 1.0, rmst, events, n)
    result = stats.logrank(_censored(times_a, event_a), _censored(times_b, event_b))
    return SurvivalComparison(float(result.statistic), float(result.pvalue),
                              math.exp(observed_minus_expected / variance), rmst, events, n)


def _censored(times: np.ndarray, events: np.ndarray) -> stats.CensoredData:
    return stats.CensoredData(uncensored=times[events], right=times[~events])


def _logrank_sums(times_a, event_a, times_b, event_b) -> tuple[float, float]:
    """O − E of ``a`` and the hypergeometric variance V, summed over the distinct event
    times (runs censored at t still at risk at t)."""
    times = np.concatenate([times_a, times_b])
    events = np.concatenate([event_a, event_b])
    o_minus_e = variance = 0.0
    for t in np.unique(times[events]):
        at_risk_a, at_risk = np.sum(times_a >= t), np.sum(times >= t)
        d_a = np.sum((times_a == t) & event_a)
        d = np.sum((times == t) & events)
        o_minus_e += d_a - d * at_risk_a / at_risk
        if at_risk > 1:
            variance += (d * (at_risk_a / at_risk) * (1 - at_risk_a / at_risk)
                         * (at_risk - d) / (at_risk - 1))
    return float(o_minus_e), float(variance)


@dataclass(frozen=True)
class CountComparison:
    """A rank test of two cells' successes per run within the budget, ``a`` against ``b``:
    the Mann–Whitney U test of independent cells (:func:`mann_whitney_test`), or with
    ``paired`` the Wilcoxon signed-rank test of cells paired by seed
    (:func:`wilcoxon_signed_rank_test`, whose docstring says what the fields then hold)."""

    statistic: float
    """U of ``a``: the pairs (run of a, run of b) where a's count is larger, ties counted ½."""
    p_value: float
    """Two-sided (exact for small samples without ties, else the normal approximation with
    tie and continuity corrections, as :func:`scipy.stats.mannwhitneyu` chooses); 1 when
    every count is the same."""
    rank_biserial: float
    """2U/(n_a·n_b) − 1, in [−1, 1]: > 0 when ``a`` tends to have more successes."""
    n: tuple[int, int]
    paired: bool = False


def mann_whitney_test(a: Sequence[float], b: Sequence[float]) -> CountComparison:
    """Compare two cells' successes per run with the Mann–Whitney U test (neither empty)."""
    if not len(a) or not len(b):
        raise ValueError("mann_whitney_test needs at least one run in each cell")
    n = (len(a), len(b))
    if len(set(a) | set(b)) == 1:  # every count equal: no ranking to test
        return CountComparison(n[0] * n[1] / 2, 1.0, 0.0, n)
    result = stats.mannwhitneyu(a, b, alternative="two-sided")
    u = float(result.statistic)
    return CountComparison(u, float(result.pvalue), 2 * u / (n[0] * n[1]) - 1, n)


def wilcoxon_signed_rank_test(a: Sequence[float], b: Sequence[float]) -> CountComparison:
    """Compare two cells' successes per run, paired by seed, with the Wilcoxon signed-rank
    test of the differences ``a[i] − b[i]`` (neither empty, the same length).

    For two cells whose runs of a seed share their random streams, e.g. R1 with and without
    the evolutionary correction, which are the same run until the first bred child: treated
    as independent samples, such a pair counts one result twice. Pairs of equal counts are
    dropped (Wilcoxon's zero method: they say nothing about the direction); the p-value is
    two-sided, exact for small samples without ties, else the normal approximation, as
    :func:`scipy.stats.wilcoxon` chooses; 1 when every difference is 0. In the returned
    :class:`CountComparison`, ``statistic`` is W⁺ (the rank sum of the positive differences),
    ``rank_biserial`` the matched-pairs rank-biserial r = (W⁺ − W⁻)/(W⁺ + W⁻) (Kerby 2014),
    in [−1, 1], > 0 when ``a`` tends to have more, and ``n`` the pairs twice.
    """
    if not len(a) or len(a) != len(b):
        raise ValueError("wilcoxon_signed_rank_test needs two cells of the same seeds, at "
                         f"least one, got {len(a)} and {len(b)}")
    differences = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    n = (len(a), len(a))
    nonzero = differences[differences != 0]
    if not len(nonzero):
        return CountComparison(0.0, 1.0, 0.0, n, paired=True)
    ranks = stats.rankdata(np.abs(nonzero))
    positive = float(ranks[nonzero > 0].sum())
    negative = float(ranks[nonzero < 0].sum())
    result = stats.wilcoxon(nonzero, alternative="two-sided")
    return CountComparison(positive, float(result.pvalue),
                           (positive - negative) / (positive + negative), n, paired=True)


def holm_adjusted(p_values: Sequence[float]) -> list[float]:
    """Holm's step-down adjusted p-values, in the order given: the i-th smallest p times
    (m − i + 1), made non-decreasing, at most 1. Rejecting where the adjusted p < α keeps the
    chance of any false rejection among the m at most α."""
    m = len(p_values)
    order = sorted(range(m), key=lambda i: p_values[i])
    adjusted, running = [0.0] * m, 0.0
    for rank, index in enumerate(order):
        running = max(running, min(1.0, (m - rank) * p_values[index]))
        adjusted[index] = running
    return adjusted


def _z_sum(alpha: float, power: float) -> float:
    return float(stats.norm.ppf(1 - alpha / 2) + stats.norm.ppf(power))


def detectable_hazard_ratio(num_events: int, *, alpha: float, power: float) -> float | None:
    """The smallest hazard ratio (> 1) a two-sided log-rank test at level ``alpha`` detects
    with probability ``power`` from ``num_events`` events split evenly between two groups
    (Schoenfeld: d = 4(z₁₋α/₂ + z_power)² / ln²HR); None without events."""
    if num_events < 1:
        return None
    return math.exp(2 * _z_sum(alpha, power) / math.sqrt(num_events))


def events_needed(hazard_ratio: float, *, alpha: float, power: float) -> float | None:
    """The events (both groups) a log-rank test needs to detect ``hazard_ratio``
    (Schoenfeld); None for a ratio of 1 (no effect to detect)."""
    if hazard_ratio <= 0 or hazard_ratio == 1:
        return None
    return 4 * _z_sum(alpha, power) ** 2 / math.log(hazard_ratio) ** 2


def detectable_rank_biserial(n_a: int, n_b: int, *, alpha: float, power: float) -> float:
    """The smallest |rank-biserial correlation| a two-sided Mann–Whitney test at ``alpha``
    detects with probability ``power`` with ``n_a`` and ``n_b`` runs (Noether:
    N = (z₁₋α/₂ + z_power)² / (12·c(1 − c)·(P − ½)²), c = n_a/N, r = 2P − 1); may exceed 1,
    meaning that no effect is detectable at that size."""
    total = n_a + n_b
    share = n_a / total
    return 2 * _z_sum(alpha, power) / math.sqrt(12 * share * (1 - share) * total)


def detectable_paired_rank_biserial(pairs: int, *, alpha: float, power: float) -> float:
    """The smallest |matched-pairs rank-biserial r| a two-sided Wilcoxon signed-rank test at
    ``alpha`` detects with probability ``power`` from ``pairs`` pairs, by the normal
    approximation of W⁺ (mean T/2, variance n(n+1)(2n+1)/24, T = n(n+1)/2, r = (2W⁺ − T)/T):
    r = 2σ(z₁₋α/₂ + z_power)/T, counting every pair (pairs of equal counts lower the power
    further); may exceed 1, meaning that no effect is detectable at that size."""
    total = pairs * (pairs + 1) / 2
    sigma = math.sqrt(pairs * (pairs + 1) * (2 * pairs + 1) / 24)
    return 2 * sigma * _z_sum(alpha, power) / total


def pairs_needed_rank_biserial(rank_biserial: float, *, alpha: float, power: float
                               ) -> float | None:
    """Pairs a Wilcoxon signed-rank test needs to detect ``rank_biserial``, from the large-n
    form of :func:`detectable_paired_rank_biserial` (r ≈ 2(z₁₋α/₂ + z_power)/√(3n)); None
    for 0."""
    if rank_biserial == 0:
        return None
    return 4 * _z_sum(alpha, power) ** 2 / (3 * rank_biserial ** 2)


def runs_needed_rank_biserial(rank_biserial: float, *, alpha: float, power: float
                              ) -> float | None:
    """Runs per cell (two equal cells) a Mann–Whitney test needs to detect
    ``rank_biserial`` (Noether); None for 0."""
    if rank_biserial == 0:
        return None
    return 2 * _z_sum(alpha, power) ** 2 / (3 * rank_biserial ** 2)

"""Statistics of a table cell over seeds (Section IV, Tables III–V).

- :func:`first_success`: the attempt of a run's first success within its budget (Table III's
  measure; scenario 3: the first attempt within 10 % of the initial distance, the ``maze``
  scenario's own success rule, already decided by the run's ``outcome`` column);
- :func:`bootstrap_median_interval`: the percentile bootstrap 95 % interval of the median:
  :data:`BOOTSTRAP_RESAMPLES` resamples of the seeds with replacement, from
  ``numpy.random.default_rng(BOOTSTRAP_SEED)``, so the same runs always give the same table;
- :class:`CellStats`: one statistic of one cell over the seeds whose run finished;
- :func:`kaplan_meier`: the Kaplan–Meier estimate of the attempts to the first success, with
  the runs that never succeed censored at their budget (not left out, as Table III's median
  over the seeds that succeeded does), its median and the median's 95 % interval
  (:class:`KaplanMeier`).

Statistics over seeds that do not depend on how a table is laid out belong here.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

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


@dataclass(frozen=True)
class CellStats:
    """One statistic of one cell over seeds."""

    values: tuple[float, ...]
    """The numbers the median is taken over (Table III: the seeds that succeeded)."""
    seeds: int
    """Seeds whose run finished."""
    succeeded: int
    """Seeds that reached at least one solution within the budget."""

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
        """``12 [8, 15] 3/5`` (median [95 % interval], seeds succeeded / seeds), or N/A."""
        share = f"{self.succeeded}/{self.seeds}"
        if self.median is None or self.succeeded == 0:
            return f"N/A {share}" if self.seeds else "no runs"
        low, high = self.interval
        return f"{_number(self.median)} [{_number(low)}, {_number(high)}] {share}"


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


def first_success_km(first_successes: Sequence[int | None], budget: int) -> KaplanMeier:
    """:func:`kaplan_meier` of attempts to the first success over runs: a run that never
    succeeded (None) is censored at ``budget``, the number of attempts it had."""
    times = [budget if first is None else first for first in first_successes]
    return kaplan_meier(times, [first is not None for first in first_successes])

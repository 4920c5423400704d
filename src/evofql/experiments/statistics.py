"""Statistics of a table cell over seeds (Section IV, Tables III–V).

- :func:`first_success`: the attempt of a run's first success within its budget (Table III's
  measure; scenario 3: the first attempt within 10 % of the initial distance, the ``maze``
  scenario's own success rule, already decided by the run's ``outcome`` column);
- :func:`bootstrap_median_interval`: the percentile bootstrap 95 % interval of the median:
  :data:`BOOTSTRAP_RESAMPLES` resamples of the seeds with replacement, from
  ``numpy.random.default_rng(BOOTSTRAP_SEED)``, so the same runs always give the same table;
- :class:`CellStats`: one statistic of one cell over the seeds whose run finished.

Statistics over seeds that do not depend on how a table is laid out belong here.
"""

from __future__ import annotations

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

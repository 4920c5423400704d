"""Confidence intervals of a benchmark's figures: the Wilson interval of a rate and the
cluster bootstrap of a statistic over episodes grouped by layout.

- :func:`wilson_interval`: Wilson's score interval of a proportion (E. B. Wilson, "Probable
  inference, the law of succession, and statistical inference", JASA 22, 1927): the p whose
  normal score test at z does not reject k successes in n,
  (p̂ + z²/2n ± z √(p̂(1 − p̂)/n + z²/4n²)) / (1 + z²/n). Unlike p̂ ± z √(p̂(1 − p̂)/n), it
  stays within [0, 1] and is not empty at 0 or n successes: 0 of 10 gives [0, 0.278].
- :func:`cluster_bootstrap_interval`: the percentile bootstrap (B. Efron, "Bootstrap
  methods: another look at the jackknife", Ann. Statist. 7, 1979; Efron & Tibshirani, "An
  Introduction to the Bootstrap", 1993, ch. 13) with the clusters resampled, not the
  episodes: the episodes of one layout share its walls and are not independent, so the
  layouts are what is drawn with replacement (a cluster, or block, bootstrap; Davison &
  Hinkley, "Bootstrap Methods and their Application", 1997, sec. 3.8), each drawn layout
  bringing all its episodes. :data:`~evofql.analysis.statistics.BOOTSTRAP_RESAMPLES`
  resamples from ``numpy.random.default_rng(seed)``, so the same data always give the same
  interval; the interval is the 2.5th and 97.5th percentiles of the resampled statistic.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from evofql.analysis.statistics import BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED, Z_95


def wilson_interval(successes: int, n: int, *, z: float = Z_95) -> tuple[float, float]:
    """Wilson's 95 % score interval (at ``z``) of the proportion ``successes`` / ``n``.

    Raises
    ------
    ValueError
        ``n`` < 1, or ``successes`` not within 0 … ``n``.
    """
    if n < 1 or not 0 <= successes <= n:
        raise ValueError(f"a proportion needs 0 <= successes <= n and n >= 1, got "
                         f"{successes} of {n}")
    share = successes / n
    scale = 1 + z * z / n
    centre = (share + z * z / (2 * n)) / scale
    half = z * math.sqrt(share * (1 - share) / n + z * z / (4 * n * n)) / scale
    low = 0.0 if successes == 0 else max(0.0, centre - half)
    high = 1.0 if successes == n else min(1.0, centre + half)
    return low, high


def cluster_bootstrap_interval(clusters: Sequence[Sequence[float]],
                               statistic: Callable[[np.ndarray], float | None], *,
                               resamples: int = BOOTSTRAP_RESAMPLES,
                               seed: int = BOOTSTRAP_SEED) -> tuple[float, float] | None:
    """Percentile bootstrap 95 % interval of ``statistic`` over the clusters' values pooled,
    the clusters resampled with replacement (see the module).

    Parameters
    ----------
    clusters : sequence of sequences of float
        The values of each cluster (a layout's episodes); at least one cluster. A cluster
        may be empty (a layout with no success, for a statistic of the successes).
    statistic : callable
        Of the pooled values of one resample (a 1-d array); None where it is undefined
        (e.g. the median of no value): such resamples are left out.
    resamples, seed
        How many resamples, drawn from ``numpy.random.default_rng(seed)``.

    Returns
    -------
    (float, float) or None
        The 2.5th and 97.5th percentiles of the statistic over the resamples where it is
        defined; None where it is defined in none.
    """
    if not clusters:
        raise ValueError("a cluster bootstrap needs at least one cluster")
    arrays = [np.asarray(values, dtype=float) for values in clusters]
    draws = np.random.default_rng(seed).integers(0, len(arrays), size=(resamples, len(arrays)))
    values = []
    for draw in draws:
        value = statistic(np.concatenate([arrays[i] for i in draw]))
        if value is not None:
            values.append(value)
    if not values:
        return None
    low, high = np.percentile(values, [2.5, 97.5])
    return float(low), float(high)

"""Discrete Fréchet distance between trajectories, and distinct solutions (Table IV).

The paper counts "solutions" without saying how two are told apart (docs/design.md, "What
the paper leaves open"). We also count *distinct* solutions: successful trajectories more than
:data:`DISTINCT_THRESHOLD_M` apart by the discrete Fréchet distance (Eiter and Mannila,
"Computing discrete Fréchet distance", TU Wien, 1994), counted greedily in attempt order: a
solution is new when it is farther than the threshold from every solution kept so far.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numba import njit

DISTINCT_THRESHOLD_M = 0.5
"""Two solutions are distinct when their discrete Fréchet distance exceeds this (m)."""
MAX_POINTS = 200
"""Trajectories are subsampled to at most this many points before comparing."""


@njit(cache=True)
def _coupling_distance(p: np.ndarray, q: np.ndarray) -> float:
    """Eiter–Mannila dynamic programme over the (n, m) table of point distances."""
    n, m = p.shape[0], q.shape[0]
    table = np.empty((n, m))
    for i in range(n):
        for j in range(m):
            d = np.sqrt((p[i, 0] - q[j, 0]) ** 2 + (p[i, 1] - q[j, 1]) ** 2)
            if i == 0 and j == 0:
                best = 0.0
            elif i == 0:
                best = table[0, j - 1]
            elif j == 0:
                best = table[i - 1, 0]
            else:
                best = min(table[i - 1, j], table[i - 1, j - 1], table[i, j - 1])
            table[i, j] = max(d, best)
    return table[n - 1, m - 1]


def subsample(curve: np.ndarray, max_points: int = MAX_POINTS) -> np.ndarray:
    """At most ``max_points`` of ``curve`` (shape (n, 2)), evenly spaced, ends kept."""
    curve = np.asarray(curve, dtype=float)
    if len(curve) <= max_points:
        return curve
    index = np.unique(np.linspace(0, len(curve) - 1, max_points).round().astype(int))
    return curve[index]


def discrete_frechet(p: np.ndarray, q: np.ndarray) -> float:
    """Discrete Fréchet distance between polylines ``p`` and ``q`` (shapes (n, 2), (m, 2)).

    The smallest, over monotone couplings of the two vertex sequences, of the largest
    distance between coupled vertices (m). Neither curve is subsampled here.
    """
    p = np.ascontiguousarray(p, dtype=float).reshape(-1, 2)
    q = np.ascontiguousarray(q, dtype=float).reshape(-1, 2)
    if len(p) == 0 or len(q) == 0:
        raise ValueError("discrete_frechet needs two non-empty curves")
    return float(_coupling_distance(p, q))


def count_distinct(curves: Sequence[np.ndarray], *,
                   threshold_m: float = DISTINCT_THRESHOLD_M,
                   max_points: int = MAX_POINTS) -> int:
    """Greedy count of curves farther than ``threshold_m`` from every curve kept before."""
    kept: list[np.ndarray] = []
    for curve in curves:
        curve = subsample(curve, max_points)
        if all(discrete_frechet(curve, other) > threshold_m for other in kept):
            kept.append(curve)
    return len(kept)

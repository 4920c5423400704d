"""Flow densities of the image regions (Section III.A, eq. (3)).

The frame is cut into ``num_regions`` vertical strips of (nearly) equal width, left to right
(the paper's R_i, R_{i+1}, R_{i+2}: left, centre, right). A region's density is the mean
flow magnitude over its pixels divided by the largest of the region means, so the densest
region has density 1. No motion at all (every mean 0) gives all-zero densities, never NaN.
"""

from __future__ import annotations

import functools

import numpy as np
from numba import njit


def strip_bounds(width: int, num_regions: int) -> np.ndarray:
    """Column edges of the strips.

    Parameters
    ----------
    width : int
        Image width W in pixels.
    num_regions : int
        Number of strips n ≥ 1, at most W.

    Returns
    -------
    ndarray, int, shape (n + 1,)
        Strip k covers columns ``bounds[k]:bounds[k + 1]``; widths differ by at most 1.
    """
    if not 1 <= num_regions <= width:
        raise ValueError(f"need 1 <= num_regions <= width ({width}), got {num_regions}")
    return _strip_bounds(int(width), int(num_regions))


@functools.lru_cache(maxsize=16)
def _strip_bounds(width: int, num_regions: int) -> np.ndarray:
    """:func:`strip_bounds`, computed once per (width, n): read-only."""
    bounds = np.linspace(0, width, num_regions + 1).round().astype(int)
    bounds.flags.writeable = False
    return bounds


def region_means(flow: np.ndarray, num_regions: int = 3) -> np.ndarray:
    """Mean flow magnitude ‖(u, v)‖ in each vertical strip, left to right.

    Parameters
    ----------
    flow : ndarray, shape (2, H, W)
        Optical flow (u, v).
    num_regions : int
        Number of strips n.

    Returns
    -------
    ndarray, float64, shape (n,)
    """
    flow = np.asarray(flow)
    if flow.ndim != 3 or flow.shape[0] != 2:
        raise ValueError(f"flow must have shape (2, H, W), got {flow.shape}")
    return _strip_means(flow, strip_bounds(flow.shape[2], num_regions))


@njit(cache=True)
def _strip_means(flow, bounds):
    # Row by row through memory, one running total per strip: each total adds its pixels in
    # the same order as strip by strip would (rows, then columns), so the same sums.
    num_regions = bounds.shape[0] - 1
    totals = np.zeros(num_regions)
    magnitude = np.empty(flow.shape[2])
    for i in range(flow.shape[1]):
        u, v = flow[0, i], flow[1, i]
        for j in range(flow.shape[2]):
            magnitude[j] = np.sqrt(np.float64(u[j]) ** 2 + np.float64(v[j]) ** 2)
        for k in range(num_regions):
            total = totals[k]
            for j in range(bounds[k], bounds[k + 1]):
                total += magnitude[j]
            totals[k] = total
    means = np.empty(num_regions)
    for k in range(num_regions):
        means[k] = totals[k] / (flow.shape[1] * (bounds[k + 1] - bounds[k]))
    return means


def normalize_densities(means: np.ndarray) -> np.ndarray:
    """Eq. (3): each region's mean divided by the largest; all zeros stay zeros.

    Parameters
    ----------
    means : ndarray, shape (n,)
        Non-negative region means.

    Returns
    -------
    ndarray, float64, shape (n,), values in [0, 1]
    """
    means = np.asarray(means, dtype=np.float64)
    largest = means.max()
    return means / largest if largest > 0 else np.zeros_like(means)


def region_densities(flow: np.ndarray, num_regions: int = 3) -> np.ndarray:
    """Normalised flow densities R_i of eq. (3), left to right.

    Parameters
    ----------
    flow : ndarray, shape (2, H, W)
        Optical flow (u, v).
    num_regions : int
        Number of vertical strips n (3 in the paper, 5 proposed in Section V).

    Returns
    -------
    ndarray, float64, shape (n,)
        Values in [0, 1]; the densest region is 1, unless there is no flow at all (all 0).
    """
    return normalize_densities(region_means(flow, num_regions))

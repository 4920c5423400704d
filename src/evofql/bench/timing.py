"""Timing helpers shared by the benchmarks: medians and spreads, printed as Rich tables."""

from __future__ import annotations

import numpy as np


def summary_ms(seconds: np.ndarray) -> tuple[float, float, float]:
    """Median, 10th and 90th percentile in milliseconds."""
    p10, median, p90 = np.percentile(seconds * 1e3, [10, 50, 90])
    return float(median), float(p10), float(p90)

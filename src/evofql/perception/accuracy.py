"""How well a flow estimate measures what the camera sees: scores against the ground truth.

Per step (:func:`score_step`), on the flow's own grid (the truth block-averaged to it, and a
grid pixel counted only if all its full-frame pixels are valid textured ones):

* relative endpoint error: mean ‖flow − truth‖ over the valid pixels / mean ‖truth‖;
* per region (the vertical strips of eq. (3)), over its valid pixels: the mean u of the
  estimate and of the truth, and the mean ‖flow‖ of each;
* the densities of eq. (3) the controller would use, over the whole strips: of the flow
  ("total") and of the flow minus the predicted rotational flow ("translational");
* the depth of the nearest valid wall pixel in each region.

Over a drive (:func:`summarize`): the median relative EPE; the share of region-steps whose
mean u has the sign of the truth's (only where the truth moves by at least
:data:`MIN_MEAN_U_PX`); the Pearson correlation of region ‖flow‖ with the truth's; the share
of steps where the left region moves more than the right exactly when the truth's does
(only where the truth's two differ by at least :data:`MIN_ORDER_GAP` of the larger); and,
for each kind of density, how well it ranks nearness: Spearman's ρ of a region's density
against the inverse of its nearest depth over the steps, averaged over the regions
(1: the denser, the nearer).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from evofql.perception.groundtruth import GroundTruth, region_nearest_depth
from evofql.perception.regions import region_densities, strip_bounds

MIN_MEAN_U_PX = 0.5
"""A region-step counts for sign agreement only if the truth's mean |u| is at least this."""
MIN_ORDER_GAP = 0.1
"""A step counts for left/right order only if the truth's two regions differ by this share."""
MIN_REGION_PIXELS = 0.02
"""Share of a region's grid pixels that must be valid for its masked means to count."""


@dataclass(frozen=True)
class StepScores:
    """The scores of one step (module docstring); arrays have one entry per region."""

    relative_epe: float
    mean_u: np.ndarray
    true_mean_u: np.ndarray
    speed: np.ndarray
    true_speed: np.ndarray
    total_densities: np.ndarray
    translational_densities: np.ndarray
    nearest_depth: np.ndarray


@dataclass(frozen=True)
class AccuracySummary:
    """Scores of a flow method over a drive (module docstring)."""

    relative_epe: float
    sign_agreement: float
    magnitude_correlation: float
    order_agreement: float
    nearness_total: float
    nearness_translational: float


def truth_on_grid(truth: GroundTruth, shape: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """The true flow block-averaged to a coarser grid, and which grid pixels are valid.

    Parameters
    ----------
    truth : GroundTruth
        At the full frame, (H, W).
    shape : (int, int)
        (H / f, W / f) for an integer f ≥ 1.

    Returns
    -------
    flow : ndarray, float64, shape (2, H / f, W / f)
    valid : ndarray, bool, shape (H / f, W / f)
        All f × f full-frame pixels of the block are valid.
    """
    factor = truth.valid.shape[0] // shape[0]
    if factor * shape[0] != truth.valid.shape[0] or factor * shape[1] != truth.valid.shape[1]:
        raise ValueError(f"a flow grid of {shape} does not divide the frame {truth.valid.shape}")
    if factor == 1:
        return truth.flow, truth.valid
    h, w = shape
    flow = truth.flow.reshape(2, h, factor, w, factor).mean(axis=(2, 4))
    valid = truth.valid.reshape(h, factor, w, factor).all(axis=(1, 3))
    return flow, valid


def masked_region_means(values: np.ndarray, mask: np.ndarray, num_regions: int) -> np.ndarray:
    """Mean of ``values`` (H, W) over the ``mask``-ed pixels of each vertical strip; NaN for a
    strip with fewer than :data:`MIN_REGION_PIXELS` of its pixels masked."""
    bounds = strip_bounds(values.shape[1], num_regions)
    means = np.full(num_regions, np.nan)
    for k, (a, b) in enumerate(itertools.pairwise(bounds)):
        m = mask[:, a:b]
        if m.mean() >= MIN_REGION_PIXELS:
            means[k] = values[:, a:b][m].mean()
    return means


def score_step(
    flow: np.ndarray,
    rotational_flow: np.ndarray | None,
    truth: GroundTruth,
    num_regions: int = 3,
) -> StepScores:
    """Score one estimated flow against the truth (module docstring).

    Parameters
    ----------
    flow : ndarray, shape (2, H / f, W / f)
        The estimate, full-frame px per frame, on its grid.
    rotational_flow : ndarray, same shape as ``flow``, optional
        The predicted rotational flow, for the translational densities (None: zero).
    truth : GroundTruth
        At the full frame.
    num_regions : int

    Returns
    -------
    StepScores
    """
    flow = np.asarray(flow, dtype=np.float64)
    true_flow, valid = truth_on_grid(truth, flow.shape[1:])
    error = np.hypot(*(flow - true_flow))[valid].sum()
    moved = np.hypot(*true_flow)[valid].sum()
    translational = flow if rotational_flow is None else flow - rotational_flow
    bounds = strip_bounds(truth.valid.shape[1], num_regions)
    return StepScores(
        relative_epe=float(error / moved) if moved > 0 else np.nan,
        mean_u=masked_region_means(flow[0], valid, num_regions),
        true_mean_u=masked_region_means(true_flow[0], valid, num_regions),
        speed=masked_region_means(np.hypot(*flow), valid, num_regions),
        true_speed=masked_region_means(np.hypot(*true_flow), valid, num_regions),
        total_densities=region_densities(flow, num_regions),
        translational_densities=region_densities(translational, num_regions),
        nearest_depth=np.where(
            [truth.valid[:, a:b].mean() >= MIN_REGION_PIXELS
             for a, b in itertools.pairwise(bounds)],
            region_nearest_depth(truth.depth, truth.valid, num_regions), np.inf),
    )


def spearman(a: np.ndarray, b: np.ndarray) -> float:
    """Spearman's rank correlation of two samples (average ranks for ties); NaN if either
    is constant or there are fewer than 3 pairs."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    if a.size < 3 or np.ptp(a) == 0 or np.ptp(b) == 0:
        return np.nan
    return float(np.corrcoef(_ranks(a), _ranks(b))[0, 1])


def _ranks(x: np.ndarray) -> np.ndarray:
    order = np.argsort(x, kind="stable")
    ranks = np.empty(x.size)
    ranks[order] = np.arange(x.size)
    _, inverse = np.unique(x, return_inverse=True)
    sums = np.bincount(inverse, weights=ranks)
    return (sums / np.bincount(inverse))[inverse]


def summarize(steps: list[StepScores]) -> AccuracySummary:
    """Scores of a drive from the scores of its steps (module docstring)."""
    if not steps:
        raise ValueError("no steps to summarize")
    mean_u = np.array([s.mean_u for s in steps])
    true_u = np.array([s.true_mean_u for s in steps])
    counted = np.isfinite(true_u) & (np.abs(true_u) >= MIN_MEAN_U_PX) & np.isfinite(mean_u)
    speed = np.array([s.speed for s in steps])
    true_speed = np.array([s.true_speed for s in steps])
    both = np.isfinite(speed) & np.isfinite(true_speed)
    left_right = np.isfinite(true_speed[:, [0, -1]]).all(axis=1)
    gap = np.abs(true_speed[:, 0] - true_speed[:, -1])
    ordered = left_right & (gap >= MIN_ORDER_GAP * np.nanmax(true_speed[:, [0, -1]], axis=1,
                                                            initial=0))
    same_order = np.sign(speed[:, 0] - speed[:, -1]) == np.sign(true_speed[:, 0]
                                                                 - true_speed[:, -1])
    return AccuracySummary(
        relative_epe=float(np.nanmedian([s.relative_epe for s in steps])),
        sign_agreement=_share(np.sign(mean_u) == np.sign(true_u), counted),
        magnitude_correlation=(float(np.corrcoef(speed[both], true_speed[both])[0, 1])
                               if both.sum() >= 3 else np.nan),
        order_agreement=_share(same_order, ordered),
        nearness_total=_nearness(steps, "total_densities"),
        nearness_translational=_nearness(steps, "translational_densities"),
    )


def _share(hits: np.ndarray, counted: np.ndarray) -> float:
    return float(hits[counted].mean()) if counted.any() else np.nan


def _nearness(steps: list[StepScores], kind: str) -> float:
    densities = np.array([getattr(s, kind) for s in steps])
    depth = np.array([s.nearest_depth for s in steps])
    rhos = []
    for k in range(depth.shape[1]):
        seen = np.isfinite(depth[:, k])
        rhos.append(spearman(densities[seen, k], 1.0 / depth[seen, k]))
    return float(np.nanmean(rhos)) if np.isfinite(rhos).any() else np.nan

"""The perception of the controller (Section III.A, Fig. 2): camera frame → gray → optical
flow (eq. (1)) → region densities (eq. (3)) → memberships (Fig. 3) → normalised firing
strengths φ of the Table I rules.

Gray conversion: BT.601 weights (0.299, 0.587, 0.114) on the uint8 RGB frame, intensities
kept on 0–255 (α of eq. (1) is in grey levels per pixel on that scale).

Defaults and why: measured on 256 × 256 synthetic textured frames
(``evofql.bench.flow.synthetic_pair``: exact moved copies of a sum of plane waves), one core
of this project's shared 2-core machine, ms per frame for the whole perception (gray + flow
+ densities + strengths). relEPE = mean endpoint error / mean true flow, 16 px from the
border; dens = largest error of the eq. (3) densities over the six motions; seq = relEPE
after 6 frames of a steady 6 px/frame pan (what warm start is for).

    down lev iter  α  warm | relEPE: 1px  3px  6px 10px rot3° zoom4% | dens  | seq  |  ms
    1    1   100   1   no  |        0.00 0.41 1.29 1.02  0.72  0.50  | 0.048 | 1.28 | 10.9
    2    1    20  10   no  |        0.13 0.11 0.73 0.71  0.38  0.24  | 0.081 | 0.72 |  1.0
    2    1    20  10   yes |        0.13 0.11 0.73 0.71  0.38  0.24  | 0.081 | 0.02 |  1.2
    2    2    20  10   no  |        0.13 0.04 0.07 0.37  0.10  0.10  | 0.059 | 0.07 |  1.5
    2    3     5  10   no  |        0.18 0.10 0.07 0.07  0.10  0.13  | 0.041 | 0.07 |  1.1
    2    3    10  10   no  |        0.16 0.08 0.03 0.04  0.08  0.10  | 0.064 | 0.03 |  1.3
    2    3    10  20   no  |        0.10 0.06 0.04 0.03  0.06  0.08  | 0.035 | 0.03 |  1.3
    2    3    10   5   no  |        0.24 0.12 0.05 0.07  0.12  0.14  | 0.078 | 0.05 |  1.3
    2    3    10  10   yes |        0.16 0.08 0.03 0.04  0.08  0.10  | 0.064 | 0.04 |  1.4
    4    2    20  10   no  |        0.20 0.14 0.06 0.07  0.13  0.16  | 0.062 | 0.06 |  0.7

Classic single-scale HS (first row) underestimates every motion of 3 px and more, by up to
100 %; warm start fixes a steady pan but not a change of motion, and keeps stale flow where
the frame has no texture; the 3-level pyramid fixes both. Default: downsample 2, 3 levels,
10 iterations, α = 20, no warm start: relEPE ≤ 0.10 on every motion, 1.3 ms per frame.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from evofql.perception.fuzzy import THIN_FULL, THIN_ZERO, MembershipShape, TNorm, firing_strengths
from evofql.perception.horn_schunck import downsample, horn_schunck, to_gray
from evofql.perception.regions import region_densities


@dataclass(frozen=True)
class PerceptionSettings:
    """Settings of :class:`FlowPerception`; the defaults fit a 2.5 ms budget on one core."""

    alpha: float = 20.0
    """α of eq. (1): HS smoothness weight, grey levels per pixel on the 0–255 scale."""
    num_iter: int = 10
    """Jacobi iterations of HS per pyramid level."""
    tol: float | None = None
    """Stop HS early when no flow component changes by more than this (px); None: never."""
    warm_start: bool = False
    """Start HS from the previous step's flow instead of zero."""
    pyramid_levels: int = 3
    """Coarse-to-fine levels of HS (1 = single scale)."""
    downsample: int = 2
    """Block-mean factor applied to the gray frame before the flow (1 = full resolution)."""
    num_regions: int = 3
    """n, the number of vertical image regions R_i of eq. (3) (3 in the paper, 5 proposed)."""
    thin_full: float = THIN_FULL
    """Density at and below which a region is fully "thin" (Fig. 3)."""
    thin_zero: float = THIN_ZERO
    """Density at and above which a region is fully "dense" (Fig. 3; dense = 1 − thin)."""
    membership_shape: MembershipShape = "linear"
    """Ramp of the thin membership between the breakpoints: "linear" or "smooth"."""
    t_norm: TNorm = "product"
    """t-norm combining a rule's memberships into its firing strength α_i: "product", "min"."""

    @property
    def num_rules(self) -> int:
        """2**n, the number of fuzzy rules (Table I has 8)."""
        return 2**self.num_regions


def num_rules(settings: PerceptionSettings) -> int:
    """2**n, the number of fuzzy rules for ``settings`` (Table I: 8)."""
    return settings.num_rules


@dataclass(frozen=True)
class PerceptionOutput:
    """What the controller sees at one step."""

    flow: np.ndarray
    """Optical flow, float32, shape (2, H / downsample, W / downsample): (u, v) in full-frame
    pixels per frame, on the (possibly downsampled) grid."""
    densities: np.ndarray
    """Region densities R_i of eq. (3), float64, shape (n,), left to right."""
    strengths: np.ndarray
    """Normalised firing strengths φ_i of the 2**n rules in Table I order; they sum to 1."""


def estimate_flow(
    prev_gray: np.ndarray,
    curr_gray: np.ndarray,
    settings: PerceptionSettings,
    initial_flow: np.ndarray | None = None,
) -> np.ndarray:
    """The flow of the pipeline between two full-resolution gray frames.

    Parameters
    ----------
    prev_gray, curr_gray : ndarray, shape (H, W)
        Gray frames on 0–255.
    settings : PerceptionSettings
    initial_flow : ndarray, shape (2, H / downsample, W / downsample), optional
        Warm start, in full-frame pixels (as returned here).

    Returns
    -------
    ndarray, float32, shape (2, H / downsample, W / downsample)
        (u, v) in full-frame pixels per frame.
    """
    factor = settings.downsample
    prev, curr = downsample(prev_gray, factor), downsample(curr_gray, factor)
    return _flow_on_grid(prev, curr, settings, initial_flow)


def _flow_on_grid(prev, curr, settings, initial_flow):
    """HS on already downsampled frames; in and out in full-frame pixels."""
    factor = settings.downsample
    start = None if initial_flow is None else initial_flow / np.float32(factor)
    flow = horn_schunck(
        prev,
        curr,
        alpha=settings.alpha,
        num_iter=settings.num_iter,
        tol=settings.tol,
        initial_flow=start,
        levels=settings.pyramid_levels,
    )
    return flow * np.float32(factor)


class FlowPerception:
    """Stateful perception: each call takes the new camera frame, compares it with the last.

    Parameters
    ----------
    settings : PerceptionSettings, optional
    """

    def __init__(self, settings: PerceptionSettings | None = None):
        self.settings = settings or PerceptionSettings()
        self.reset()

    @property
    def num_rules(self) -> int:
        """2**n, the length of ``strengths``."""
        return self.settings.num_rules

    def reset(self) -> None:
        """Forget the previous frame and flow (call at the start of every attempt)."""
        self._prev: np.ndarray | None = None
        self._flow: np.ndarray | None = None

    def __call__(self, frame: np.ndarray) -> PerceptionOutput:
        """Perceive one camera frame.

        Parameters
        ----------
        frame : ndarray, uint8, shape (H, W, 3)
            RGB camera frame (gray (H, W) frames work too).

        Returns
        -------
        PerceptionOutput
            On the first frame after :meth:`reset`: zero flow, zero densities and the
            strengths of all-zero densities (the all-"thin" rule fires alone).
        """
        s = self.settings
        curr = downsample(to_gray(frame), s.downsample)
        if self._prev is None:
            flow = np.zeros((2, *curr.shape), dtype=np.float32)
        else:
            start = self._flow if s.warm_start else None
            flow = _flow_on_grid(self._prev, curr, s, start)
        self._prev, self._flow = curr, flow
        densities = region_densities(flow, s.num_regions)
        strengths = firing_strengths(
            densities,
            t_norm=s.t_norm,
            thin_full=s.thin_full,
            thin_zero=s.thin_zero,
            shape=s.membership_shape,
        )
        return PerceptionOutput(flow=flow, densities=densities, strengths=strengths)

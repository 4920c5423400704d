"""Fuzzification of the region densities and the firing strengths of the rules
(Section III.A, Fig. 3, Table I; FQL after Jouffe 1998).

Each density x ∈ [0, 1] has two memberships, "thin" (T) and "dense" (D). Fig. 3 does not give
their shape; our default (docs/design.md) is thin = 1 for x ≤ 0.55, falling linearly to 0 at
x ≥ 0.85, and dense = 1 − thin. ``shape="smooth"`` replaces the linear ramp by a cubic
smoothstep between the same breakpoints.

With n regions there are 2**n rules, one for every T/D combination, numbered as in Table I:
the left region is the most significant binary digit and T (0) comes before D (1), so for
n = 3 rule 1 = T T T, rule 2 = T T D, …, rule 8 = D D D (index 0 … 7 here). The firing
strength α_i of a rule is the t-norm (product by default, or min) of its memberships, and
φ_i = α_i / Σ α are the normalised strengths the controller uses.
"""

from __future__ import annotations

import functools
from typing import Literal

import numpy as np

from evofql.perception.sonar_sets import pattern_labels
from evofql.perception.stall import STALL_LABELS

MembershipShape = Literal["linear", "smooth"]
TNorm = Literal["product", "min"]
THIN_FULL = 0.55
"""Density at and below which a region is fully "thin" (our default, docs/design.md)."""
THIN_ZERO = 0.85
"""Density at and above which a region is fully "dense" (our default, docs/design.md)."""


def thin_membership(
    x: np.ndarray,
    *,
    thin_full: float = THIN_FULL,
    thin_zero: float = THIN_ZERO,
    shape: MembershipShape = "linear",
) -> np.ndarray:
    """Membership μ_T(x) of "thin" (Fig. 3).

    Parameters
    ----------
    x : array_like
        Densities (eq. (3)), any shape.
    thin_full, thin_zero : float
        Breakpoints, ``thin_full < thin_zero``: μ_T = 1 for x ≤ thin_full, 0 for x ≥ thin_zero.
    shape : {"linear", "smooth"}
        The ramp between the breakpoints: linear, or cubic smoothstep.

    Returns
    -------
    ndarray, float64, same shape as ``x``, values in [0, 1]
    """
    if not thin_full < thin_zero:
        raise ValueError(f"need thin_full < thin_zero, got {thin_full}, {thin_zero}")
    ramp = np.clip((np.asarray(x, dtype=np.float64) - thin_full) / (thin_zero - thin_full), 0, 1)
    if shape == "smooth":
        ramp = ramp * ramp * (3.0 - 2.0 * ramp)
    elif shape != "linear":
        raise ValueError(f"shape must be 'linear' or 'smooth', got {shape!r}")
    return 1.0 - ramp


def memberships(densities: np.ndarray, **membership) -> np.ndarray:
    """Memberships (thin, dense) of each region.

    Parameters
    ----------
    densities : array_like, shape (n,)
        Region densities R_i (eq. (3)).
    **membership
        ``thin_full``, ``thin_zero``, ``shape`` of :func:`thin_membership`.

    Returns
    -------
    ndarray, float64, shape (n, 2)
        Column 0 is μ_T, column 1 is μ_D = 1 − μ_T.
    """
    thin = thin_membership(np.asarray(densities, dtype=np.float64).reshape(-1), **membership)
    return np.stack((thin, 1.0 - thin), axis=1)


def rule_digits(num_regions: int) -> np.ndarray:
    """The T/D pattern of every rule in Table I order.

    Returns
    -------
    ndarray, int, shape (2**n, n)
        ``digits[i, r]`` is 0 (T) or 1 (D) for region r (0 = left) in rule i.
    """
    rules = np.arange(2**num_regions)[:, None]
    return (rules >> np.arange(num_regions - 1, -1, -1)) & 1


@functools.lru_cache(maxsize=8)
def _dense_digits(num_regions: int) -> np.ndarray:
    """``rule_digits(num_regions) == 1``, computed once per n: read-only."""
    dense = rule_digits(num_regions) == 1
    dense.flags.writeable = False
    return dense


def rule_labels(num_regions: int, bearing_sets: int = 0, stall: bool = False,
                sonar: bool = False) -> list[str]:
    """Names of the rules in Table I order, e.g. ``["TTT", "TTD", …, "DDD"]``; with
    ``sonar``, each Table I rule once per pattern of the sonar groups'
    near / far sets (:mod:`evofql.perception.sonar_sets`): ``["TTT/FFF", "TTT/FFN", …]``;
    with ``bearing_sets`` fuzzy sets over the target's bearing (:func:`bearing_memberships`), each
    of those once per set, the set after them: ``["TTT/L", "TTT/A", "TTT/R", "TTD/L", …]``;
    with ``stall``, each of those once per mode of :mod:`evofql.perception.stall`, seek
    then follow: ``["TTT/L/S", "TTT/L/F", …]``."""
    labels = ["".join("TD"[d] for d in row) for row in rule_digits(num_regions)]
    if sonar:
        labels = [f"{rule}/{pattern}" for rule in labels for pattern in pattern_labels()]
    if bearing_sets:
        labels = [f"{rule}/{b}" for rule in labels for b in BEARING_LABELS[bearing_sets]]
    if stall:
        labels = [f"{rule}/{mode}" for rule in labels for mode in STALL_LABELS]
    return labels


BEARING_LABELS = {3: ("L", "A", "R"), 5: ("LL", "L", "A", "R", "RR")}
"""The fuzzy sets over the target's bearing, from the leftmost: for 3, left / ahead / right."""


def bearing_memberships(bearing_rad: float, sets: int, span_rad: float) -> np.ndarray:
    """Memberships of the target's bearing in ``sets`` fuzzy sets (:data:`BEARING_LABELS`).

    Triangles centred evenly from ``+span_rad`` (the leftmost set; > 0 is to the left, as
    the environment's ``target_bearing``) to ``−span_rad``, each falling to 0 at its
    neighbours' centres, the outer ones held at 1 beyond ±``span_rad``: a partition of unity,
    so the memberships sum to 1 and the rule strengths they multiply still do.

    Returns
    -------
    ndarray, shape (sets,)
    """
    if sets not in BEARING_LABELS:
        raise ValueError(f"bearing sets must be one of {', '.join(map(str, BEARING_LABELS))}, "
                         f"got {sets}")
    centres = np.linspace(span_rad, -span_rad, sets)
    width = centres[0] - centres[1]
    bearing = float(np.clip(bearing_rad, -span_rad, span_rad))
    return np.clip(1.0 - np.abs(bearing - centres) / width, 0.0, 1.0)


def firing_strengths(
    densities: np.ndarray, *, t_norm: TNorm = "product", **membership
) -> np.ndarray:
    """Normalised firing strengths φ_i = α_i / Σ α of the 2**n rules (Table I order).

    Parameters
    ----------
    densities : array_like, shape (n,)
        Region densities R_i (eq. (3)), left to right.
    t_norm : {"product", "min"}
        How a rule combines the memberships of its regions into α_i.
    **membership
        ``thin_full``, ``thin_zero``, ``shape`` of :func:`thin_membership`.

    Returns
    -------
    ndarray, float64, shape (2**n,)
        Non-negative, summing to 1.
    """
    thin = thin_membership(np.asarray(densities, dtype=np.float64).reshape(-1), **membership)
    # Rule i takes μ_D of the regions its digits mark D and μ_T of the others (memberships).
    picked = np.where(_dense_digits(thin.shape[0]), 1.0 - thin, thin)
    if t_norm == "product":
        alpha = picked.prod(axis=1)
    elif t_norm == "min":
        alpha = picked.min(axis=1)
    else:
        raise ValueError(f"t_norm must be 'product' or 'min', got {t_norm!r}")
    # Σ α > 0 always: with μ_D = 1 − μ_T the rule that takes the larger membership of every
    # region fires with at least 0.5**n.
    return alpha / alpha.sum()

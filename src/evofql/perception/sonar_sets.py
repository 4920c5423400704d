"""Fuzzy sets over the sonars: how near a wall is on the left, ahead and on the right.

The paper's state sees obstacles only through the flow densities of eq. (3), which a
wall without texture, a wall seen edge-on or a robot turning on the spot can leave thin;
the reward of Table II and the safety routine of Section V read the sonars already.
``PerceptionSettings.sonar_sets`` gives the controller's state the front ring too, in
three groups of the P3-DX's front sonars (:data:`evofql.world.robot.SONAR_LAYOUT`):

* left: sonars 0 and 1 (90° and 50° left);
* ahead: the four central sonars 2–5 of Section III.A (±30°, ±10°);
* right: sonars 6 and 7 (50° and 90° right).

A group's reading is its nearest sonar's; its membership in "near" (``N``) is 1 at and
below ``near_m``, 0 at and beyond ``far_m`` (and when nothing is detected), linear between,
and "far" (``F``) is 1 − near. As Table I does for the regions, each combination of the
three groups' sets is one pattern (``FFF``, ``FFN``, …, ``NNN``, the left group the most
significant), its strength the product of its memberships: the 8 strengths sum to 1, and
each rule of the flow is split by them.
"""

from __future__ import annotations

import numpy as np

SONAR_GROUPS = ((0, 1), (2, 3, 4, 5), (6, 7))
"""The front sonars of each group, left to right: left, ahead, right."""
SONAR_SET_LABELS = ("F", "N")
"""A group's two sets, in the Q-table's order: far, near."""
NEAR_M = 0.3
"""The default distance at and below which a group is fully near (the safety distance of
the ``evofql`` preset)."""
FAR_M = 0.8
"""The default distance at and beyond which a group is fully far (the sonars reach 1 m)."""


def near_memberships(sonar: np.ndarray, near_m: float, far_m: float) -> np.ndarray:
    """Membership in "near" of each group of :data:`SONAR_GROUPS`.

    Parameters
    ----------
    sonar : array_like, shape (16,)
        The sonar ranges (m; :data:`evofql.world.robot.NO_DETECTION` when nothing is seen).
    near_m, far_m : float
        ``0 <= near_m < far_m``: fully near at and below, fully far at and beyond.

    Returns
    -------
    ndarray, float64, shape (3,)
    """
    if not 0 <= near_m < far_m:
        raise ValueError(f"need 0 <= near_m < far_m, got {near_m} and {far_m}")
    ranges = np.asarray(sonar, dtype=np.float64)
    nearest = np.array([ranges[list(group)].min() for group in SONAR_GROUPS])
    return np.clip((far_m - nearest) / (far_m - near_m), 0.0, 1.0)


def pattern_labels() -> list[str]:
    """The 8 patterns in the Q-table's order: ``["FFF", "FFN", …, "NNN"]``."""
    count = len(SONAR_GROUPS)
    return ["".join(SONAR_SET_LABELS[(k >> (count - 1 - g)) & 1] for g in range(count))
            for k in range(2**count)]


def pattern_strengths(sonar: np.ndarray, near_m: float, far_m: float) -> np.ndarray:
    """The strengths of the 8 patterns of :func:`pattern_labels`: they sum to 1.

    Returns
    -------
    ndarray, float64, shape (8,)
    """
    near = near_memberships(sonar, near_m, far_m)
    strengths = np.ones(1)
    for membership in near:
        strengths = np.outer(strengths, [1.0 - membership, membership]).ravel()
    return strengths

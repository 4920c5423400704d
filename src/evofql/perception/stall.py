"""A memory of recent progress toward the target: the "seek" / "follow" mode of the state.

Bug2 (Lumelsky and Stepanov 1987) drives toward the goal until an obstacle blocks it, then
follows the obstacle's boundary until it is nearer the goal than where it met it. A fuzzy
controller whose state holds only the flow and the target's bearing cannot do the second
half: behind a wall that faces the target, the same rules fire at every step and send it
back into the same dead end. :class:`StallMemory` gives the state that memory as a crisp
two-set input, from the target distance of the robot's own odometry (the knowledge R1's
progress term uses):

* **seek** (``S``) while the attempt keeps reaching new closest distances to the target;
* **follow** (``F``) once it has not come ``margin_m`` closer than its closest distance so far
  for ``window_steps`` control steps; back to *seek* as soon as it does.

Each rule of the controller is split by the two sets (``PerceptionSettings.stall_window_s``):
what the table learns to do in a dead end has rules of its own, apart from those that drive
toward the target. The sets are crisp (memberships 1 and 0), so the rule strengths still sum
to 1.
"""

from __future__ import annotations

import numpy as np

STALL_LABELS = ("S", "F")
"""The two sets, in the Q-table's order: seek, follow."""
_SEEK = np.array([1.0, 0.0])
_FOLLOW = np.array([0.0, 1.0])


class StallMemory:
    """The seek / follow mode of an attempt, from its target distances step by step.

    Parameters
    ----------
    window_steps : int
        Control steps without a new closest distance (by ``margin_m``) that switch to follow.
    margin_m : float
        How much closer than the closest distance so far counts as a new one (m).
    """

    def __init__(self, window_steps: int, margin_m: float):
        if window_steps < 1:
            raise ValueError(f"the stall window must be at least one control step, got "
                             f"{window_steps}")
        if margin_m < 0:
            raise ValueError(f"the stall margin must be >= 0 m, got {margin_m}")
        self.window_steps = window_steps
        self.margin_m = margin_m
        self.closest_m = np.inf
        self.steps_since_closer = 0

    def start(self, target_distance_m: float) -> np.ndarray:
        """Begin an attempt at ``target_distance_m``: seek."""
        self.closest_m = float(target_distance_m)
        self.steps_since_closer = 0
        return _SEEK

    def update(self, target_distance_m: float) -> np.ndarray:
        """The memberships of (seek, follow) after one more control step."""
        if target_distance_m < self.closest_m - self.margin_m:
            self.closest_m = float(target_distance_m)
            self.steps_since_closer = 0
        else:
            self.steps_since_closer += 1
        return _FOLLOW if self.following else _SEEK

    @property
    def following(self) -> bool:
        """Whether the mode is follow."""
        return self.steps_since_closer >= self.window_steps

"""The sonar safety routine: Section V's hybrid extension, and our ring of it.

Section V proposes a hybrid controller: when a central sonar (2–5, ±10° and ±30°) reads
below a distance, the robot runs an escape routine instead of the learned controller. Ours
(``safety_distance_m``) escapes with a4, back then turn right; that step is neither chosen
nor learned by the controller.

The central sonars do not see a wall beside or behind the body, and learning across
generated layouts showed where attempts end: in a pilot run of the ``evofql`` preset with the
target's bearing on the train split (``results/navigator-pilots``), 84 % of 206 attempts
ended in a collision, 169 of them with every central sonar reading beyond the routine's
0.3 m at the last step: the body touching a wall beside or behind it (driving along a wall,
or a4 backing into one). The ring (``safety_ring_m``) watches the
other sonars of the P3-DX's two rings too, each step in this order:

1. a central sonar below ``safety_distance_m``: a4, unless a rear sonar (8–15) reads below
   ``ring_m`` (backing up would hit it): then the arc turn (a2 / a3) toward the side whose
   sonars read farther;
2. a side sonar (0, 1 on the left; 6, 7 on the right) below ``ring_m``: the arc away from
   the nearer side (a3 from a wall on the left, a2 from one on the right);
3. a rear sonar below ``ring_m``: a1, forward, away from it.

Each is a fixed reflex like Section V's, not learned: the steps it takes are the routine's.
"""

from __future__ import annotations

import numpy as np

from evofql.world import robot

A1_FORWARD, A2_LEFT, A3_RIGHT, A4_ESCAPE = 0, 1, 2, 3
"""Table I's actions by index."""
LEFT_SONARS = (0, 1)
"""The front ring's left side: 90° and 50°."""
RIGHT_SONARS = (6, 7)
"""The front ring's right side: −50° and −90°."""
REAR_SONARS = tuple(range(8, 16))
"""The rear ring."""


def safety_action(sonar: np.ndarray, safety_distance_m: float | None,
                  ring_m: float | None = None) -> int | None:
    """The routine's action for the 16 sonar readings ``sonar``, or None: the controller's
    step (module docstring). ``safety_distance_m`` None: the routine is off; ``ring_m``
    None: Section V's central routine alone."""
    if safety_distance_m is None:
        return None
    central = sonar[list(robot.CENTRAL_SONARS)].min() < safety_distance_m
    if ring_m is None:
        return A4_ESCAPE if central else None
    left, right = sonar[list(LEFT_SONARS)].min(), sonar[list(RIGHT_SONARS)].min()
    rear = sonar[list(REAR_SONARS)].min() < ring_m
    if central:
        if not rear:
            return A4_ESCAPE
        return A2_LEFT if left > right else A3_RIGHT
    if min(left, right) < ring_m:
        return A3_RIGHT if left < right else A2_LEFT
    return A1_FORWARD if rear else None

"""An artificial potential field (Khatib 1986, "Real-time obstacle avoidance for
manipulators and mobile robots", IJRR 5(1)) on the sonars and the target's bearing.

The force on the robot, in its own frame, is the sum of

- an attraction of unit magnitude towards the goal, along ``target_bearing`` (the gradient of
  a conic well, U = d(robot, goal); Khatib's quadratic well would grow with the distance and
  drown the repulsion far from the goal), and
- a repulsion from each sonar's echo at range ρ (m) within the influence distance ρ₀,
  Khatib's FIRAS gradient η (1/ρ − 1/ρ₀) / ρ² pointing from the echo back along the
  sonar's ray; nothing beyond ρ₀ (nor where the sonar detects nothing).

η is set by :attr:`PotentialFieldSettings.balance_m`, the range at which one echo pushes
as hard as the goal pulls.

The force's direction, its angle θ to the heading (rad, > 0 left), is driven with Table I's
actions: a1 for |θ| within ``deadband_rad``, else the arc towards it (a2 left, a3 right);
a4 (back then turn right) when the front is blocked, a central sonar
(:data:`~evofql.world.robot.CENTRAL_SONARS`) reading below ``blocked_m``. Like every
gradient descent on such a field it stops in local minima: in a U-shaped wall opening
towards the robot with the goal behind it, the attraction and the repulsion of the U's
bottom cancel, and the robot turns back and forth (or backs off) inside the U.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from evofql.baselines.goal_seeking import ESCAPE, SONAR_HEADINGS_RAD, steer_action
from evofql.environment.rollout import Transition
from evofql.world import robot


@dataclass(frozen=True)
class PotentialFieldSettings:
    """The field and its driving (distances in m, angles in rad)."""

    influence_m: float = 0.8
    """ρ₀: echoes farther than this do not repel (the sonars reach 1 m)."""
    balance_m: float = 0.25
    """The range at which one echo's repulsion equals the attraction (sets η): 0.11 m beyond
    the collision distance d_l = 0.14 m. A wall seen by several sonars pushes harder. Chosen
    by trying on ``tests/scenarios/turning-corridor.yaml`` (docs/baselines.md): 0.2–0.3 m got
    round its turn from every jittered start tried, 0.35 m weaved and stalled at the corner."""
    deadband_rad: float = 0.15
    """Largest angle of the force to the heading still driven with a1: about 3.5 arc
    periods' turn (0.044 rad each), so the robot does not weave on a straight way."""
    blocked_m: float = 0.22
    """A central sonar reading below this blocks the front: a4. 0.08 m more than the
    collision distance d_l = 0.14 m."""

    @property
    def repulsion_gain_m3(self) -> float:
        """η (m³): the gain at which an echo at ``balance_m`` repels with unit force."""
        rho, rho0 = self.balance_m, self.influence_m
        return rho ** 2 / (1 / rho - 1 / rho0)


def field_force(sonar: np.ndarray, target_bearing_rad: float,
                settings: PotentialFieldSettings) -> np.ndarray:
    """The total force (x ahead, y left; units of the attraction) on the robot."""
    sonar = np.asarray(sonar, dtype=np.float64)
    if sonar.shape != (robot.NUM_SONARS,):
        raise ValueError(f"sonar must have shape ({robot.NUM_SONARS},), got {sonar.shape}")
    force = np.array([math.cos(target_bearing_rad), math.sin(target_bearing_rad)])
    near = sonar < settings.influence_m
    rho = sonar[near]
    magnitude = settings.repulsion_gain_m3 * (1 / rho - 1 / settings.influence_m) / rho ** 2
    headings = SONAR_HEADINGS_RAD[near]
    force -= np.array([np.sum(magnitude * np.cos(headings)), np.sum(magnitude * np.sin(headings))])
    return force


def potential_field_action(sonar: np.ndarray, target_bearing_rad: float,
                           settings: PotentialFieldSettings) -> tuple[int, float]:
    """The action and the force's angle to the heading (rad) for these sonar ranges (m) and
    the target's bearing (rad, > 0 left)."""
    force = field_force(sonar, target_bearing_rad, settings)
    angle = math.atan2(force[1], force[0])
    if np.asarray(sonar)[list(robot.CENTRAL_SONARS)].min() < settings.blocked_m:
        return ESCAPE, angle
    return steer_action(angle, settings.deadband_rad), angle


class PotentialFieldPolicy:
    """Khatib's potential field on Table I's four actions (module docstring); no learning.

    Parameters
    ----------
    settings : PotentialFieldSettings, optional
    """

    def __init__(self, settings: PotentialFieldSettings | None = None):
        self.settings = settings or PotentialFieldSettings()
        self._details: dict[str, Any] = {}

    def reset(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> None:
        self._details = {}

    def act(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> int:
        action, angle = potential_field_action(observation["sonar"], info["target_bearing"],
                                               self.settings)
        self._details = {"force_angle_rad": angle}
        return action

    def observe(self, transition: Transition) -> None:
        """Nothing to learn."""

    def step_details(self) -> dict[str, Any]:
        return dict(self._details)

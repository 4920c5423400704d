"""Bug2 (Lumelsky & Stepanov 1987, "Path-planning strategies for a point mobile automaton
moving amidst unknown obstacles of arbitrary shape", Algorithmica 2), on the sonars and the
odometry.

At the start of an attempt the policy puts the goal G in the odometry frame (from the pose
and the target's distance and bearing, :func:`~evofql.baselines.goal_seeking.goal_position`)
and draws the *m-line*, the straight line from the start S to G. Then it alternates two
modes, exposed as ``mode`` by :meth:`Bug2Policy.step_details`:

- ``to-goal``: motion to the goal, heading for G (from a point of the m-line that is motion
  along it, up to the swing of the heading within the dead band). A *hit*: a central sonar
  (:data:`~evofql.world.robot.CENTRAL_SONARS`, ±10° and ±30°) reads less than ``hit_m``
  and less than the distance to G. The hit point H and its distance d(H, G) are recorded and
  the mode becomes
- ``follow``: boundary following with the wall on the left
  (:class:`~evofql.baselines.wall_following.WallFollower`; the left because a4 turns right)
  until the robot is back on the m-line (within ``mline_tolerance_m`` of it, having been off
  it since the hit) at a point closer to G than H by at least ``leave_margin_m``, and the way
  to G is free (every sonar within ``free_half_angle_rad`` of G's bearing reads more than
  ``free_m``, or more than the distance to G). Then it *leaves* the boundary: ``to-goal``.

Bug2's other ending, back at H without a leave point (the goal is unreachable), is not
tested for: the robot follows the boundary until the time limit.

Table I's robot turns only on arcs (0.28 m radius) or with a4, so the continuous intents
become actions: a heading change within ± ``deadband_rad`` is a1, else the arc towards it
(:func:`~evofql.baselines.goal_seeking.steer_action`); the follower backs off with a4 when a
central sonar is nearer than its ``escape_m``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from evofql.baselines.goal_seeking import goal_position, sonars_towards, steer_action
from evofql.baselines.wall_following import WallFollower, WallFollowSettings
from evofql.environment.rollout import Transition
from evofql.world import robot
from evofql.world.robot import Pose, wrapped_angle

TO_GOAL, FOLLOW = "to-goal", "follow"
"""Bug2's two modes."""


@dataclass(frozen=True)
class Bug2Settings:
    """The thresholds of :class:`Bug2Policy` (distances in m, angles in rad)."""

    hit_m: float = 0.5
    """A central sonar reading below this ends the motion to the goal. An a3 arc turned
    through 90° sweeps the body's outer front corner 0.50 m ahead of the axle, 0.33 m ahead
    of the front sonars; 0.5 m leaves room to turn onto the boundary after an oblique hit."""
    mline_tolerance_m: float = 0.1
    """Within this distance of the m-line the robot is on it: five a1 periods, so a crossing
    at any angle above 12° is seen in at least one period."""
    leave_margin_m: float = 0.1
    """How much closer to the goal than the hit point a leave point must be: the arcs' few
    centimetres of error must not make the hit point itself one."""
    free_m: float = 0.8
    """The way to the goal is free when the sonars towards it read beyond this (or beyond
    the goal): room for the arc that turns towards it (0.5 m) and a third more. Stricter than
    "not a hit at once" (``hit_m``): where every leave point of a boundary has another
    obstacle within this distance towards the goal, the robot never leaves it (the held-out
    ``pillars``, docs/baselines.md)."""
    free_half_angle_rad: float = math.radians(45)
    """Sonars within this angle of the goal's bearing are the ones towards it: at least two
    of the 16 (40° apart at the sides, 20° at the front)."""
    deadband_rad: float = 0.1
    """Largest heading error to the goal still driven with a1: about two arc periods' turn."""
    follow: WallFollowSettings = field(default_factory=WallFollowSettings)
    """The boundary following."""


def mline_offset_m(position: tuple[float, float], start: tuple[float, float],
                   goal: tuple[float, float]) -> float:
    """Distance (m) of ``position`` from the line through ``start`` and ``goal``."""
    dx, dy = goal[0] - start[0], goal[1] - start[1]
    length = math.hypot(dx, dy)
    if length == 0:
        return math.hypot(position[0] - start[0], position[1] - start[1])
    return abs(dx * (position[1] - start[1]) - dy * (position[0] - start[0])) / length


def way_is_free(sonar: np.ndarray, bearing_rad: float, goal_distance_m: float,
                settings: Bug2Settings) -> bool:
    """Whether every sonar towards the goal (bearing in the robot frame, rad) reads beyond
    ``free_m`` or beyond the goal."""
    towards = np.asarray(sonar, dtype=np.float64)[sonars_towards(bearing_rad,
                                                                 settings.free_half_angle_rad)]
    return bool(np.all(towards > min(settings.free_m, goal_distance_m)))


class Bug2Policy:
    """Bug2 on Table I's four actions (module docstring); no learning.

    Parameters
    ----------
    settings : Bug2Settings, optional
    """

    def __init__(self, settings: Bug2Settings | None = None):
        self.settings = settings or Bug2Settings()
        self.follower = WallFollower(self.settings.follow)
        self.mode = TO_GOAL
        self.start_point = self.goal = (0.0, 0.0)
        self.hit_distance_m: float | None = None
        """d(H, G) of the latest hit (m); None before the first."""
        self._left_mline = False
        self.num_hits = 0

    def reset(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> None:
        self.start_point = (info["x"], info["y"])
        self.goal = goal_position(info)
        self.mode, self.hit_distance_m, self._left_mline, self.num_hits = TO_GOAL, None, False, 0

    def act(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> int:
        sonar = np.asarray(observation["sonar"], dtype=np.float64)
        pose = Pose(info["x"], info["y"], info["yaw"])
        position = (pose.x, pose.y)
        to_goal = math.hypot(self.goal[0] - pose.x, self.goal[1] - pose.y)
        bearing = wrapped_angle(math.atan2(self.goal[1] - pose.y, self.goal[0] - pose.x)
                                - pose.yaw)
        if self.mode == FOLLOW and self._leaves(sonar, position, bearing, to_goal):
            self.mode = TO_GOAL
        if self.mode == TO_GOAL:
            ahead = sonar[list(robot.CENTRAL_SONARS)].min()
            if ahead >= min(self.settings.hit_m, to_goal):
                return steer_action(bearing, self.settings.deadband_rad)
            self.mode, self.hit_distance_m, self._left_mline = FOLLOW, to_goal, False
            self.num_hits += 1
            self.follower.start(sonar, pose)
        return self.follower.act(sonar, pose)

    def _leaves(self, sonar: np.ndarray, position: tuple[float, float], bearing: float,
                to_goal: float) -> bool:
        """Bug2's leave test in ``follow`` mode (module docstring)."""
        on_mline = (mline_offset_m(position, self.start_point, self.goal)
                    <= self.settings.mline_tolerance_m)
        self._left_mline = self._left_mline or not on_mline
        return (on_mline and self._left_mline
                and to_goal <= self.hit_distance_m - self.settings.leave_margin_m
                and way_is_free(sonar, bearing, to_goal, self.settings))

    def observe(self, transition: Transition) -> None:
        """Nothing to learn."""

    def step_details(self) -> dict[str, Any]:
        return {"mode": self.mode, "hits": self.num_hits}

"""Whether a scenario leaves room for learning: the reach rule and the greedy-descent share.

A learner can only be judged on a scenario that is within reach in time and whose reward
leads somewhere (docs/scenarios.md, "The reach rule"). Two figures measure that, both on the
occupancy grid of :mod:`evofql.world.metrics` (walls inflated by the robot's clearance):

* **time share**: the shortest collision-free path ℓ
(:func:`evofql.world.metrics.shortest_path_length`),
  driven straight at a1's speed, as a share of the scenario's time limit;
* **greedy share**: from how much of the free space reachable from the start a greedy descent
  of the straight-line distance to the target ends in the goal region rather than stuck at a
  wall. This is what the progress term of R1 (Table II, conditions 2 and 3: the change of the
  distance to the target, ``pdt − dt``) rewards: a step that brings the robot straight-line
  closer. Where the descent sticks, the reward leads into a dead end.

The rule (:class:`ReachRule`): the time share is at most 40 % and the greedy share at least
50 %. :func:`warn_if_out_of_reach` issues a :class:`ScenarioReachWarning` for each broken part.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np
from numba import njit

from evofql.world.metrics import CLEARANCE_M, GRID_M, occupancy, shortest_path_length
from evofql.world.robot import WHEEL_RADIUS_M, DriveSettings, Pose
from evofql.world.scenario import Scenario

A1_SPEED_M_S = DriveSettings().forward_rad_s * WHEEL_RADIUS_M
"""a1's forward speed with the default drive settings: 2.0 rad/s × 0.0975 m = 0.195 m/s."""

_NEIGHBOURS = tuple((di, dj) for di in (-1, 0, 1) for dj in (-1, 0, 1) if di or dj)


class ScenarioReachWarning(UserWarning):
    """A scenario breaks the reach rule: out of reach in time, or R1 leads into walls."""


@dataclass(frozen=True)
class ReachRule:
    """The rule a scenario must keep to leave room for learning (docs/scenarios.md)."""

    max_time_share: float = 0.4
    """Most of the time limit the shortest path may take, driven at ``speed_m_s``."""
    min_greedy_share: float = 0.5
    """Least share of the free space from which a greedy descent reaches the goal."""
    speed_m_s: float = A1_SPEED_M_S
    """Speed the shortest path is driven at (a1's, m/s)."""


@dataclass(frozen=True)
class GreedyDescentMap:
    """Where a greedy descent of the straight-line distance to the target succeeds."""

    free: np.ndarray
    """bool, shape (nx, ny): cells reachable from the start (robot centre clear of walls)."""
    reaches_goal: np.ndarray
    """bool, shape (nx, ny): free cells whose descent ends in the goal region."""
    origin: tuple[float, float]
    """World position (x, y) of cell (0, 0)."""
    grid_m: float

    @property
    def share(self) -> float:
        """Share (0–1) of the free cells whose descent reaches the goal."""
        return float(self.reaches_goal[self.free].mean())


@dataclass(frozen=True)
class ReachReport:
    """The two figures of a scenario, and the rule they are judged by."""

    scenario: str
    shortest_path_m: float
    """ℓ: metres from the start to the goal region around the walls (inf if none)."""
    time_limit_s: float
    descent: GreedyDescentMap = field(repr=False, compare=False)
    rule: ReachRule

    @property
    def greedy_share(self) -> float:
        """Share (0–1) of the reachable free space whose greedy descent reaches the goal."""
        return self.descent.share

    @property
    def drive_time_s(self) -> float:
        """Seconds the shortest path takes at the rule's speed."""
        return self.shortest_path_m / self.rule.speed_m_s

    @property
    def time_share(self) -> float:
        """``drive_time_s`` as a share of the time limit."""
        return self.drive_time_s / self.time_limit_s

    def problems(self) -> list[str]:
        """One line per broken part of the rule; empty when the scenario keeps it."""
        found = []
        if not self.time_share <= self.rule.max_time_share:
            found.append(
                f"{self.scenario}: the shortest path ({self.shortest_path_m:.1f} m) takes "
                f"{self.drive_time_s:.0f} s at a1's {self.rule.speed_m_s:.3f} m/s, "
                f"{self.time_share:.0%} of the {self.time_limit_s:g} s limit "
                f"(the rule allows {self.rule.max_time_share:.0%})")
        if not self.greedy_share >= self.rule.min_greedy_share:
            found.append(
                f"{self.scenario}: a greedy descent of the distance to the target reaches the "
                f"goal from {self.greedy_share:.0%} of the free space (the rule asks "
                f"{self.rule.min_greedy_share:.0%}): R1's progress term leads into walls")
        return found

    def lines(self) -> list[str]:
        """The figures as lines for a terminal."""
        return [
            f"shortest path: {self.shortest_path_m:.2f} m, {self.drive_time_s:.0f} s at a1's "
            f"{self.rule.speed_m_s:.3f} m/s = {self.time_share:.0%} of the "
            f"{self.time_limit_s:g} s limit (rule: <= {self.rule.max_time_share:.0%})",
            f"greedy descent of the distance to the target reaches the goal from "
            f"{self.greedy_share:.0%} of the free space (rule: >= "
            f"{self.rule.min_greedy_share:.0%})",
        ]


def _start_cell(scenario: Scenario, origin: tuple[float, float], grid_m: float
                ) -> tuple[int, int]:
    return (round((scenario.start.x - origin[0]) / grid_m),
            round((scenario.start.y - origin[1]) / grid_m))


def reachable_cells(blocked: np.ndarray, start: tuple[int, int]) -> np.ndarray:
    """Cells connected to ``start`` through free cells, 8-connected (the cells the shortest
    path of :func:`evofql.world.metrics.shortest_path_length` can reach)."""
    return _flood_fill(np.ascontiguousarray(blocked), start[0], start[1])


@njit(cache=True)
def _flood_fill(blocked: np.ndarray, start_i: int, start_j: int) -> np.ndarray:
    """Breadth-first flood fill of the free cells from (start_i, start_j), 8-connected."""
    nx, ny = blocked.shape
    reached = np.zeros((nx, ny), dtype=np.bool_)
    queue = np.empty(nx * ny, dtype=np.int64)
    reached[start_i, start_j] = True
    queue[0], head, tail = start_i * ny + start_j, 0, 1
    while head < tail:
        i, j = divmod(queue[head], ny)
        head += 1
        for di in (-1, 0, 1):
            for dj in (-1, 0, 1):
                a, b = i + di, j + dj
                if ((di or dj) and 0 <= a < nx and 0 <= b < ny and not blocked[a, b]
                        and not reached[a, b]):
                    reached[a, b] = True
                    queue[tail] = a * ny + b
                    tail += 1
    return reached


def greedy_descent_ends(distance: np.ndarray, free: np.ndarray, goal: np.ndarray
                        ) -> np.ndarray:
    """Where a greedy descent of ``distance`` from each free cell comes to rest.

    From a cell the descent moves to the free 8-neighbour of least distance if that is less
    than the cell's own; it rests in the goal, or where no neighbour is less (a local
    minimum: stuck at a wall).

    Parameters
    ----------
    distance : ndarray, shape (nx, ny)
        Straight-line distance of each cell to the target.
    free : ndarray of bool, shape (nx, ny)
        Cells the robot's centre may occupy.
    goal : ndarray of bool, shape (nx, ny)
        Cells where the descent has arrived and stops.

    Returns
    -------
    ndarray of int, shape (nx, ny)
        Flat index of the resting cell of each free cell (of itself for a blocked cell).
    """
    nx, ny = distance.shape
    padded = np.pad(np.where(free, distance, np.inf), 1, constant_values=np.inf)
    flat = np.arange(nx * ny).reshape(nx, ny)
    best = np.where(free, distance, np.inf)
    step = flat.copy()
    for di, dj in _NEIGHBOURS:
        neighbour = padded[1 + di:1 + di + nx, 1 + dj:1 + dj + ny]
        better = free & ~goal & (neighbour < best)
        best = np.where(better, neighbour, best)
        step = np.where(better, flat + di * ny + dj, step)
    step = step.ravel()
    # Pointer jumping: after k rounds each cell points 2^k steps down its descent.
    while True:
        jumped = step[step]
        if np.array_equal(jumped, step):
            return step.reshape(nx, ny)
        step = jumped


def greedy_descent_map(scenario: Scenario, *, clearance_m: float = CLEARANCE_M,
                       grid_m: float = GRID_M) -> GreedyDescentMap:
    """Greedy descent from every cell reachable from the start, on the grid of walls
    inflated by ``clearance_m``; the goal region is the target disc, or the disc of the
    success fraction from the nominal start (``Scenario.goal_radius_m``)."""
    blocked, origin = occupancy(scenario, clearance_m=clearance_m, grid_m=grid_m)
    start = _start_cell(scenario, origin, grid_m)
    blocked[start] = False
    free = reachable_cells(blocked, start)
    xs = origin[0] + grid_m * np.arange(blocked.shape[0])
    ys = origin[1] + grid_m * np.arange(blocked.shape[1])
    distance = np.hypot(xs[:, None] - scenario.target.x, ys[None, :] - scenario.target.y)
    goal = distance <= scenario.goal_radius_m()
    ends = greedy_descent_ends(distance, free, goal)
    reaches = free & goal.ravel()[ends]
    return GreedyDescentMap(free=free, reaches_goal=reaches, origin=origin, grid_m=grid_m)


def greedy_descent_share(scenario: Scenario, *, clearance_m: float = CLEARANCE_M,
                         grid_m: float = GRID_M) -> float:
    """Share of the free space reachable from the start whose greedy descent of the
    straight-line distance to the target reaches the goal (:func:`greedy_descent_map`)."""
    return greedy_descent_map(scenario, clearance_m=clearance_m, grid_m=grid_m).share


def check_reach(scenario: Scenario, rule: ReachRule | None = None) -> ReachReport:
    """Measure both figures of ``scenario`` against ``rule`` (the default rule if None)."""
    return ReachReport(scenario=scenario.source, shortest_path_m=shortest_path_length(scenario),
                       time_limit_s=scenario.time_limit_s,
                       descent=greedy_descent_map(scenario), rule=rule or ReachRule())


def warn_if_out_of_reach(scenario: Scenario, rule: ReachRule | None = None) -> ReachReport:
    """:func:`check_reach`, with a :class:`ScenarioReachWarning` for each broken part."""
    report = check_reach(scenario, rule)
    for problem in report.problems():
        warnings.warn(problem, ScenarioReachWarning, stacklevel=2)
    return report


def straight_run_m(scenario: Scenario, *, margin_m: float = 0.0, step_m: float = 0.02,
                   limit_m: float = 20.0) -> float:
    """How far the robot drives straight ahead from the nominal start before its body,
    grown by ``margin_m`` on every side, touches a wall (to ``step_m``; ``limit_m`` if it
    never does); a negative margin shrinks it. A run that lengthens by about ``|margin_m|``
    when the body shrinks ends head-on against a wall; one that lengthens much more ended
    where the end of a wall clipped the side of the robot."""
    start = scenario.start
    for k in range(math.ceil(limit_m / step_m) + 1):
        run = k * step_m
        pose = Pose(x=start.x + run * math.cos(start.yaw),
                           y=start.y + run * math.sin(start.yaw), yaw=start.yaw)
        if not scenario.body_clear_of_walls(pose, margin_m=margin_m):
            return max(run - step_m, 0.0)
    return limit_m

"""Per-run navigation metrics beyond the paper's: success rate and SPL.

SPL, success weighted by path length (Anderson et al., "On Evaluation of Embodied
Navigation Agents", 2018): (1/N) Σᵢ Sᵢ ℓᵢ / max(pᵢ, ℓᵢ) over N attempts, with Sᵢ = 1 for a
success, pᵢ the path the robot drove and ℓᵢ the shortest path from the start to the goal.
Here ℓ is the length of the any-angle shortest path (Lazy Theta*, :mod:`evofql.world.geodesic`)
through the free cells of an occupancy grid of the walls inflated by the robot's clearance,
from the start's cell to the rim of the goal region (the target disc, or the disc of the
scenario's success fraction). Its segments run at any angle, so on open floor ℓ is the
straight distance, where a path along the 8 grid directions would be up to 8 % longer
(1.082× at 22.5°); it is never longer than the 8-connected grid path.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from evofql.world.geodesic import theta_star_length
from evofql.world.robot import BODY_SIZE_M
from evofql.world.scenario import Scenario, ScenarioError

CLEARANCE_M = BODY_SIZE_M[1] / 2
"""How far the shortest path keeps from the walls: half the body's width, the least room
the robot needs to pass."""
GRID_M = 0.05
"""Cell size of the occupancy grid."""
MAX_GRID_CELLS = 4_000_000
"""Most cells an occupancy grid may have (100 m × 100 m at 5 cm)."""


def occupancy(scenario: Scenario, *, clearance_m: float, grid_m: float
              ) -> tuple[np.ndarray, tuple[float, float]]:
    """A boolean grid, True where a point is within ``clearance_m`` of a wall, and the
    world position of cell (0, 0); a :class:`ScenarioError` for a scenario too large to grid."""
    xmin, xmax, ymin, ymax = scenario.bounds(margin=0.5)
    cells = math.ceil((xmax - xmin) / grid_m) * math.ceil((ymax - ymin) / grid_m)
    if cells > MAX_GRID_CELLS:
        raise ScenarioError(f"{scenario.source}: spans {xmax - xmin:.0f} m x {ymax - ymin:.0f} m, "
                            f"too large for an occupancy grid of {grid_m:g} m cells "
                            f"(at most {MAX_GRID_CELLS} cells)")
    xs = np.arange(xmin, xmax, grid_m)
    ys = np.arange(ymin, ymax, grid_m)
    blocked = np.zeros((len(xs), len(ys)), dtype=bool)
    for wall in scenario.walls:
        # Only the cells within the wall's footprint grown by the clearance (and a cell)
        # can be blocked by it: test those.
        corners = np.asarray(wall.corners())
        reach = clearance_m + grid_m
        i0, i1 = np.searchsorted(xs, (corners[:, 0].min() - reach, corners[:, 0].max() + reach))
        j0, j1 = np.searchsorted(ys, (corners[:, 1].min() - reach, corners[:, 1].max() + reach))
        px, py = np.meshgrid(xs[i0:i1], ys[j0:j1], indexing="ij")
        c, s = math.cos(wall.yaw), math.sin(wall.yaw)
        dx, dy = px - wall.center[0], py - wall.center[1]
        along, across = c * dx + s * dy, -s * dx + c * dy
        out_along = np.maximum(np.abs(along) - wall.length / 2, 0)
        out_across = np.maximum(np.abs(across) - wall.thickness / 2, 0)
        blocked[i0:i1, j0:j1] |= np.hypot(out_along, out_across) <= clearance_m
    return blocked, (float(xs[0]), float(ys[0]))


def shortest_path_length(scenario: Scenario, *, clearance_m: float = CLEARANCE_M,
                         grid_m: float = GRID_M) -> float:
    """ℓ: metres from the start to the goal region around the walls; inf if none."""
    blocked, (x0, y0) = occupancy(scenario, clearance_m=clearance_m, grid_m=grid_m)
    start = (round((scenario.start.x - x0) / grid_m), round((scenario.start.y - y0) / grid_m))
    blocked[start] = False
    target = scenario.target
    return grid_m * theta_star_length(blocked, *start, (target.x - x0) / grid_m,
                                      (target.y - y0) / grid_m,
                                      scenario.goal_radius_m() / grid_m)


def success_weighted_by_path_length(successes: Sequence[bool], path_lengths: Sequence[float],
                                    shortest_m: float) -> float:
    """SPL over attempts: mean of Sᵢ ℓ / max(pᵢ, ℓ); 0 for no attempts or no path."""
    if not successes or not math.isfinite(shortest_m):
        return 0.0
    terms = [shortest_m / max(p, shortest_m) if s else 0.0
             for s, p in zip(successes, path_lengths, strict=True)]
    return float(np.mean(terms))

"""Any-angle shortest paths on an occupancy grid: Lazy Theta*, compiled with numba.

Theta* (Nash, Daniel, Koenig and Felner, "Theta*: Any-Angle Path Planning on Grids", AAAI
2007) is A* over the 8 neighbours of each grid cell in which a cell may take its
predecessor's parent as its own parent when it sees it, so that a path's segments run at any
angle between cell centres instead of along the 8 grid directions. Lazy Theta* (Nash, Koenig
and Tovey, "Lazy Theta*: Any-Angle Path Planning and Path Length Analysis in 3D", AAAI 2010)
checks that sight only when the cell is taken from the queue, one check per cell instead of
one per neighbour.

Conventions
-----------
* Units are cells: cell (i, j) is the unit square centred on the point (i, j), and a path's
  vertices are cell centres. A segment is clear when every cell it passes through is free;
  where it passes exactly through the corner of four cells (a diagonal step), only the two
  cells it enters count, so the grid's connectivity is the 8-connected one.
* A cell is taken up again whenever a shorter path to it is proposed (no closed set). With
  that, the result is never longer than the shortest 8-connected grid path to a cell in the
  goal disc: a segment only ever replaces grid steps that are no shorter.
* The goal is a disc, and the heuristic the straight distance to it. A cell outside the disc
  that sees the nearest point of its rim offers its length plus that distance; a cell inside
  offers the length up to where its last segment enters the disc. The search ends when no
  queued cell can beat the best offer.
* Vertices at cell centres stand off a wall's corner by up to a cell (half a cell on
  average), so a path that bends round a corner comes out longer than the exact shortest
  path past the walls the grid stands for by about that much per radian of bend (4 cm on
  the 84° bend round the end of a wall in ``tests/world/test_metrics.py``); on open floor it is
  exact.
"""

from __future__ import annotations

import heapq
import math

import numpy as np
from numba import njit


@njit(cache=True)
def segment_is_clear(blocked: np.ndarray, ax: float, ay: float, bx: float, by: float
                     ) -> bool:
    """Whether the segment from (ax, ay) to (bx, by), in cell units, passes only through free
    cells of ``blocked`` (bool, shape (nx, ny)) inside the grid (Amanatides and Woo's walk)."""
    nx, ny = blocked.shape
    i, j = math.floor(ax + 0.5), math.floor(ay + 0.5)
    dx, dy = bx - ax, by - ay
    step_i = 1 if dx > 0 else -1
    step_j = 1 if dy > 0 else -1
    # Segment parameter t (0 at a, 1 at b) where it next crosses a column or row boundary.
    next_i = (i + 0.5 * step_i - ax) / dx if dx != 0 else np.inf
    next_j = (j + 0.5 * step_j - ay) / dy if dy != 0 else np.inf
    span_i = abs(1.0 / dx) if dx != 0 else np.inf
    span_j = abs(1.0 / dy) if dy != 0 else np.inf
    while True:
        if not (0 <= i < nx and 0 <= j < ny) or blocked[i, j]:
            return False
        if min(next_i, next_j) >= 1.0:
            return True
        if next_i <= next_j:
            i += step_i
            if next_i == next_j:
                j += step_j
                next_j += span_j
            next_i += span_i
        else:
            j += step_j
            next_j += span_j


@njit(cache=True)
def _sees_rim(blocked: np.ndarray, i: int, j: int, tx: float, ty: float, radius: float
              ) -> bool:
    """Whether the segment from cell (i, j), outside the disc of ``radius`` around
    (tx, ty), to the nearest point of the disc's rim is clear."""
    dx, dy = tx - i, ty - j
    rim = 1.0 - radius / math.sqrt(dx * dx + dy * dy)
    return segment_is_clear(blocked, i, j, i + rim * dx, j + rim * dy)


@njit(cache=True)
def _entry_length(length: float, ax: float, ay: float, bx: float, by: float, tx: float,
                  ty: float, radius: float) -> float:
    """``length`` plus the distance from a to where the segment from a to b, which ends in
    the disc of ``radius`` around (tx, ty), enters it (0 where a is in the disc already)."""
    dx, dy = bx - ax, by - ay
    ox, oy = ax - tx, ay - ty
    outside = ox * ox + oy * oy - radius * radius
    if outside <= 0:
        return length
    # Smallest root t of |a + t (b - a) - target|² = radius²; the segment's length is 1.
    a2, half_b = dx * dx + dy * dy, dx * ox + dy * oy
    t = (-half_b - math.sqrt(max(half_b * half_b - a2 * outside, 0.0))) / a2
    return length + t * math.sqrt(a2)


@njit(cache=True)
def _straight_to_goal(x: float, y: float, target_x: float, target_y: float,
                      radius: float) -> float:
    """Straight distance from (x, y) to the goal disc (0 inside it): the search's heuristic."""
    return max(math.sqrt((target_x - x) ** 2 + (target_y - y) ** 2) - radius, 0.0)


@njit(cache=True)
def theta_star_length(blocked: np.ndarray, start_i: int, start_j: int, target_x: float,
                      target_y: float, radius: float) -> float:
    """Length, in cells, of the Lazy Theta* path on ``blocked`` (bool, shape (nx, ny)) from
    the centre of the free cell (start_i, start_j) to the disc of ``radius`` cells around
    (target_x, target_y); inf if no path reaches it."""
    nx, ny = blocked.shape
    length = np.full(nx * ny, np.inf)  # of a path checked segment by segment
    parent = np.full(nx * ny, -1, dtype=np.int64)
    proposed = np.full(nx * ny, np.inf)  # of a path whose last segment is not checked yet
    proposed_parent = np.full(nx * ny, -1, dtype=np.int64)
    start = start_i * ny + start_j
    proposed[start] = 0.0
    proposed_parent[start] = start
    best = np.inf
    queue = [(0.0, start)]
    while queue:
        key, cell = heapq.heappop(queue)
        if key >= best:
            break
        i, j = cell // ny, cell % ny
        rest = _straight_to_goal(i, j, target_x, target_y, radius)
        if proposed[cell] == np.inf or key > proposed[cell] + rest:
            continue  # taken up already, or superseded by a shorter proposal
        through, via = proposed[cell], proposed_parent[cell]
        proposed[cell] = np.inf
        if not segment_is_clear(blocked, via // ny, via % ny, i, j):
            # Theta*'s path 1: a grid step from the neighbour with the shortest checked path.
            through = np.inf
            for di in range(-1, 2):
                for dj in range(-1, 2):
                    a, b = i + di, j + dj
                    if (di or dj) and 0 <= a < nx and 0 <= b < ny:
                        step = length[a * ny + b] + math.sqrt(di * di + dj * dj)
                        if step < through:
                            through, via = step, a * ny + b
        if not through < length[cell]:
            continue
        length[cell], parent[cell] = through, via
        ui, uj = via // ny, via % ny
        if rest == 0:
            best = min(best, _entry_length(length[via], ui, uj, i, j, target_x, target_y,
                                           radius))
            continue
        if through + rest < best and _sees_rim(blocked, i, j, target_x, target_y, radius):
            best = through + rest
        # Theta*'s path 2 to each neighbour, through this cell's parent: checked when taken up.
        for di in range(-1, 2):
            for dj in range(-1, 2):
                a, b = i + di, j + dj
                if (di == 0 and dj == 0) or not (0 <= a < nx and 0 <= b < ny) or blocked[a, b]:
                    continue
                neighbour = a * ny + b
                skip = length[via] + math.sqrt((a - ui) ** 2 + (b - uj) ** 2)
                if skip < proposed[neighbour] and skip < length[neighbour]:
                    proposed[neighbour], proposed_parent[neighbour] = skip, via
                    heapq.heappush(queue, (skip + _straight_to_goal(a, b, target_x, target_y,
                                                                     radius), neighbour))
    return best

"""The ``maze`` family: an open grid maze with loops, dead ends and traps on the straight way.

The maze is a grid of square cells inside a closed boundary. Its passages are first a
spanning tree of the cells (a depth-first walk that moves to an unvisited neighbour drawn
uniformly, backing up where there is none: long passages and many dead ends); then each inner
wall the tree left standing is removed with a probability drawn from ``open_share``, and
each removal closes a loop. The start is the middle of a corner cell (drawn), facing one of
that cell's open sides (drawn); the target the middle of a cell drawn uniformly among those
at least ``min_distance_m`` from the start in a straight line and from ``min_steps`` to as
many steps from cell to cell as the path budget allows (``path_budget_m`` over the cell
size), and among those, where there are any, only cells where a greedy walk over the cells
towards the target sticks (:meth:`Grid.greedy_walk_sticks`). Walls in a row are written as
one wall.

A maze draw is kept only where the greedy descent of the straight-line distance from the start
sticks before the goal (:attr:`LayoutPlan.needs_trap`): the straight way leads into a dead end
or against a wall that must be gone round, a U-shaped trap for a reward that pays for getting
closer. A draw with no cell for the target is refused (None).
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from evofql.world.layouts.geometry import LayoutPlan, WallList, counted, mm
from evofql.world.robot import BODY_CENTER_X_M

_STEPS = ((1, 0), (0, 1), (-1, 0), (0, -1))
"""Moves to the east, north, west and south neighbour: heading k is 90k degrees."""


@dataclass(frozen=True)
class MazeSettings:
    """The ranges a maze is drawn from (lengths in metres)."""

    cells: tuple[int, int] = (5, 7)
    """Cells along each side (each side drawn on its own)."""
    cell_m: tuple[float, float] = (1.1, 1.3)
    """Side of a cell (between the walls' centre lines)."""
    open_share: tuple[float, float] = (0.15, 0.35)
    """Range of the chance that an inner wall left by the spanning tree is removed."""
    path_budget_m: float = 9.0
    """Longest way from the start's cell to the target's, cell middle to cell middle."""
    min_steps: int = 4
    """Fewest steps from the start's cell to the target's."""
    min_distance_m: float = 3.0
    """Least straight-line distance from the start to the target."""


@dataclass(frozen=True)
class Grid:
    """The maze's walls: ``east[i, j]`` between cell (i, j) and (i + 1, j), ``north[i, j]``
    between (i, j) and (i, j + 1)."""

    east: np.ndarray
    north: np.ndarray

    @property
    def shape(self) -> tuple[int, int]:
        return self.north.shape[0], self.east.shape[1]

    def open_moves(self, cell: tuple[int, int]) -> list[int]:
        """The headings (0–3) in which a move from ``cell`` passes no wall."""
        i, j = cell
        nx, ny = self.shape
        blocked = (i == nx - 1 or self.east[i, j], j == ny - 1 or self.north[i, j],
                   i == 0 or self.east[i - 1, j], j == 0 or self.north[i, j - 1])
        return [k for k in range(4) if not blocked[k]]

    def steps_from(self, cell: tuple[int, int]) -> np.ndarray:
        """Fewest moves from ``cell`` to every cell (breadth first)."""
        steps = np.full(self.shape, -1)
        steps[cell] = 0
        queue = deque([cell])
        while queue:
            i, j = queue.popleft()
            for k in self.open_moves((i, j)):
                a, b = i + _STEPS[k][0], j + _STEPS[k][1]
                if steps[a, b] < 0:
                    steps[a, b] = steps[i, j] + 1
                    queue.append((a, b))
        return steps

    def greedy_walk_sticks(self, first: tuple[int, int], last: tuple[int, int]) -> bool:
        """Whether a walk from ``first`` that always moves to the open neighbour nearest to
        ``last`` in a straight line, while that is nearer than its own cell, stops short of
        ``last``: the straight way leads into a wall, on the grid of cells."""
        cell = first

        def distance(c: tuple[int, int]) -> float:
            return math.hypot(c[0] - last[0], c[1] - last[1])

        while cell != last:
            best = min(((cell[0] + _STEPS[k][0], cell[1] + _STEPS[k][1])
                        for k in self.open_moves(cell)), key=distance)
            if distance(best) >= distance(cell):
                return True
            cell = best
        return False

    def dead_ends(self) -> int:
        """Cells with a single open side."""
        nx, ny = self.shape
        return sum(len(self.open_moves((i, j))) == 1 for i in range(nx) for j in range(ny))


def draw_grid(rng: np.random.Generator, nx: int, ny: int, open_share: float) -> Grid:
    """A spanning tree of the nx × ny cells by a randomised depth-first walk, then each inner
    wall left standing removed with probability ``open_share``."""
    grid = Grid(east=np.ones((nx - 1, ny), dtype=bool), north=np.ones((nx, ny - 1), dtype=bool))
    visited = np.zeros((nx, ny), dtype=bool)
    first = (int(rng.integers(nx)), int(rng.integers(ny)))
    visited[first] = True
    stack = [first]
    while stack:
        i, j = stack[-1]
        fresh = [k for k, (di, dj) in enumerate(_STEPS)
                 if 0 <= i + di < nx and 0 <= j + dj < ny and not visited[i + di, j + dj]]
        if not fresh:
            stack.pop()
            continue
        k = fresh[int(rng.integers(len(fresh)))]
        a, b = i + _STEPS[k][0], j + _STEPS[k][1]
        if k in (0, 2):
            grid.east[min(i, a), j] = False
        else:
            grid.north[i, min(j, b)] = False
        visited[a, b] = True
        stack.append((a, b))
    grid.east[grid.east & (rng.random(grid.east.shape) < open_share)] = False
    grid.north[grid.north & (rng.random(grid.north.shape) < open_share)] = False
    return grid


def _runs(line: np.ndarray) -> list[tuple[int, int]]:
    """(first, end) of each run of True in a 1-d array."""
    padded = np.concatenate(([False], line, [False])).astype(int)
    changes = np.flatnonzero(np.diff(padded))
    return list(zip(changes[::2].tolist(), changes[1::2].tolist(), strict=True))


def draw_maze(rng: np.random.Generator, settings: MazeSettings = MazeSettings()
              ) -> LayoutPlan | None:
    """One maze drawn with ``rng``; None where no cell is fit for the target."""
    nx, ny = (int(v) for v in rng.integers(settings.cells[0], settings.cells[1] + 1, size=2))
    cell = round(rng.uniform(*settings.cell_m), 2)
    open_share = rng.uniform(*settings.open_share)
    grid = draw_grid(rng, nx, ny, open_share)
    first = ((0, 0), (nx - 1, 0), (0, ny - 1), (nx - 1, ny - 1))[int(rng.integers(4))]
    steps = grid.steps_from(first)
    i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    straight = cell * np.hypot(i - first[0], j - first[1])
    fit = ((steps >= settings.min_steps) & (steps <= settings.path_budget_m // cell)
           & (straight >= settings.min_distance_m))
    candidates = [(int(a), int(b)) for a, b in np.argwhere(fit)]
    if not candidates:
        return None
    trapping = [c for c in candidates if grid.greedy_walk_sticks(first, c)]
    candidates = trapping or candidates
    last = candidates[int(rng.integers(len(candidates)))]
    moves = grid.open_moves(first)
    heading = moves[int(rng.integers(len(moves)))]
    walls = WallList(rng)
    walls.rectangle((nx * cell, ny * cell))
    for row in range(ny - 1):
        for a, b in _runs(grid.north[:, row]):
            walls.segment((a * cell, (row + 1) * cell), (b * cell, (row + 1) * cell))
    for column in range(nx - 1):
        for a, b in _runs(grid.east[column, :]):
            walls.segment(((column + 1) * cell, a * cell), ((column + 1) * cell, b * cell))
    # The axle stands ahead of the body's middle: put the body's middle on the cell's.
    ahead = -BODY_CENTER_X_M
    start = ((first[0] + 0.5) * cell + ahead * _STEPS[heading][0],
             (first[1] + 0.5) * cell + ahead * _STEPS[heading][1])
    passages = grid.east.size + grid.north.size - int(grid.east.sum() + grid.north.sum())
    loops = passages - (nx * ny - 1)
    description = (f"A {nx} x {ny} maze of {cell:.2f} m cells with {counted(loops, 'loop')} "
                   f"and {counted(grid.dead_ends(), 'dead end')}; the target "
                   f"{counted(int(steps[last]), 'cell')} from the start.")
    return LayoutPlan(start=(mm(start[0]), mm(start[1]), 90.0 * heading),
                      target=(mm((last[0] + 0.5) * cell), mm((last[1] + 0.5) * cell)),
                      walls=tuple(walls.entries), description=description, needs_trap=True)

"""The ``rooms`` family: two to four rooms in a closed hall, joined by doors that stand off the
straight line from the start to the target.

Two or three rooms stand in a row, four in a 2 × 2 block; each room's width and depth are
drawn from ``room_m``. The start is drawn in the first room and the target in the last (the
opposite corner room of a block), each at least ``inner_margin_m`` from the walls, the target
at least ``min_distance_m`` from the start (drawn again, at most ``target_tries`` times, else
the draw is refused). Rooms in a
row are joined by a door in each wall between them; a block by doors in three of its four
inner walls (the one left closed drawn), or with ``loop_share`` in all four, a loop. Every
door's middle is drawn along its wall, at least ``door_margin_m`` from the wall's ends, and
its edges at least ``line_clear_m`` from where the straight line from the start to the target
crosses that wall, so the straight way leads into a wall. A draw with no room for a door is
refused (None). The hall is then turned and mirrored by one of a rectangle's eight symmetries
(drawn).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from evofql.world.layouts.geometry import (
    WALL_HALF_M,
    Frame,
    LayoutPlan,
    Point,
    WallList,
    counted,
)


@dataclass(frozen=True)
class RoomsSettings:
    """The ranges a layout of rooms is drawn from (lengths in metres)."""

    rooms: tuple[int, int] = (2, 4)
    room_m: tuple[float, float] = (2.4, 3.6)
    """Width and depth of each room (between the walls' centre lines)."""
    door_m: tuple[float, float] = (0.9, 1.2)
    """Clear width of a door, between the faces of the walls' ends."""
    door_margin_m: float = 0.1
    """Least distance of a door from the ends of its wall."""
    line_clear_m: float = 0.3
    """Least distance of a door's edges from the start–target line's crossing of its wall."""
    loop_share: float = 0.5
    """Chance that a 2 × 2 block has its fourth door."""
    inner_margin_m: float = 0.6
    """Least distance of the start and the target from the walls of their rooms."""
    min_distance_m: float = 3.0
    """Least straight-line distance from the start to the target."""
    target_tries: int = 20
    """Targets drawn before a draw without one far enough is refused."""


@dataclass(frozen=True)
class _SharedWall:
    """The wall between two neighbouring rooms: along y at x = ``at`` (``vertical``) or along
    x at y = ``at``, from ``lo`` to ``hi``."""

    vertical: bool
    at: float
    lo: float
    hi: float

    def point(self, along: float) -> Point:
        return (self.at, along) if self.vertical else (along, self.at)

    def crossing(self, a: Point, b: Point) -> float | None:
        """Where the segment from ``a`` to ``b`` crosses this wall's line (the coordinate
        along the wall), None where it does not."""
        across, along = (0, 1) if self.vertical else (1, 0)
        if (a[across] - self.at) * (b[across] - self.at) >= 0:
            return None
        t = (self.at - a[across]) / (b[across] - a[across])
        return a[along] + t * (b[along] - a[along])


def _edges(sizes: list[float]) -> list[float]:
    return [0.0, *(round(float(v), 2) for v in np.cumsum(sizes))]


def _door_middle(rng: np.random.Generator, wall: _SharedWall, width: float,
                 settings: RoomsSettings, start: Point, target: Point) -> float | None:
    """A door's middle drawn uniformly over the places its rules allow; None if none does."""
    keep = settings.door_margin_m + width / 2 + WALL_HALF_M
    lo, hi = wall.lo + keep, wall.hi - keep
    crossing = wall.crossing(start, target)
    pieces = [(lo, hi)]
    if crossing is not None:
        clear = settings.line_clear_m + width / 2
        pieces = [(lo, min(hi, crossing - clear)), (max(lo, crossing + clear), hi)]
    allowed = [(a, b) for a, b in pieces if b > a]
    if not allowed:
        return None
    total = sum(hi - lo for lo, hi in allowed)
    u = rng.uniform(0.0, total)
    for lo, hi in allowed:
        if u <= hi - lo:
            return round(lo + u, 2)
        u -= hi - lo
    return round(allowed[-1][1], 2)


def draw_rooms(rng: np.random.Generator, settings: RoomsSettings = RoomsSettings()
               ) -> LayoutPlan | None:
    """One layout of rooms drawn with ``rng``; None where the target or a door finds no
    place."""
    count = int(rng.integers(settings.rooms[0], settings.rooms[1] + 1))
    rows, cols = (2, 2) if count == 4 else (1, count)
    xs = _edges(list(rng.uniform(*settings.room_m, size=cols)))
    ys = _edges(list(rng.uniform(*settings.room_m, size=rows)))
    frame = Frame.drawn(rng, (xs[-1], ys[-1]))
    margin = settings.inner_margin_m

    def inside(col: int, row: int) -> Point:
        return (round(rng.uniform(xs[col] + margin, xs[col + 1] - margin), 2),
                round(rng.uniform(ys[row] + margin, ys[row + 1] - margin), 2))

    start = inside(0, 0)
    target = next((t for t in (inside(cols - 1, rows - 1) for _ in range(settings.target_tries))
                   if math.dist(start, t) >= settings.min_distance_m), None)
    if target is None:
        return None
    shared = [_SharedWall(True, xs[c], ys[r], ys[r + 1]) for r in range(rows)
              for c in range(1, cols)]
    shared += [_SharedWall(False, ys[r], xs[c], xs[c + 1]) for r in range(1, rows)
               for c in range(cols)]
    closed = None
    if count == 4 and rng.random() >= settings.loop_share:
        closed = int(rng.integers(len(shared)))
    walls = WallList(rng, frame)
    walls.rectangle((xs[-1], ys[-1]))
    for index, wall in enumerate(shared):
        if index == closed:
            walls.segment(wall.point(wall.lo), wall.point(wall.hi))
            continue
        width = round(rng.uniform(*settings.door_m), 2)
        middle = _door_middle(rng, wall, width, settings, start, target)
        if middle is None:
            return None
        # A wall reaches half its thickness past its end point: the door is clear ``width``.
        walls.segment(wall.point(wall.lo), wall.point(middle - width / 2 - WALL_HALF_M))
        walls.segment(wall.point(middle + width / 2 + WALL_HALF_M), wall.point(wall.hi))
    centre = ((xs[0] + xs[1]) / 2, (ys[0] + ys[1]) / 2)
    facing = round(math.degrees(math.atan2(centre[1] - start[1], centre[0] - start[0])))
    doors = len(shared) - (closed is not None)
    loop = ", in a loop" if count == 4 and closed is None else ""
    description = (f"{count} rooms in a {xs[-1]:.2f} x {ys[-1]:.2f} m hall, joined by "
                   f"{counted(doors, 'door')} off the straight way{loop}.")
    return LayoutPlan(start=(*frame.point(start), frame.angle(facing)),
                      target=frame.point(target), walls=tuple(walls.entries),
                      description=description)

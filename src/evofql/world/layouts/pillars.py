"""The ``pillars`` family: a closed hall of pillars and short walls, with several routes
between them.

The start stands ``end_m`` from one end wall of the hall and the target ``end_m`` from the
other, each across the hall's width drawn; the start faces the target. The first short wall
is drawn across the straight line between them (its middle at a share ``across_at`` of the
way, turned from square to the line by at most ``across_turn_deg``); the other short walls
(boxes ``thickness_m`` thick) and the pillars (boxes of two sides drawn from ``pillar_m``)
are placed uniformly over the hall, turned by a whole number of degrees. Each keeps a
clear gap of at least ``gap_m`` to every other obstacle and to the hall's walls, so the robot
passes round every obstacle on both sides, and at least ``keep_clear_m`` from the start and
the target; a placement that breaks that is tried again, at most ``tries`` times, and then
left out. The hall is then turned and mirrored by one of a rectangle's eight symmetries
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
    footprint,
    gap,
)


@dataclass(frozen=True)
class PillarsSettings:
    """The ranges a hall of pillars is drawn from (lengths in metres, yaws in degrees)."""

    length_m: tuple[float, float] = (6.5, 8.0)
    """From the start's end wall to the target's."""
    width_m: tuple[float, float] = (5.0, 7.0)
    pillars: tuple[int, int] = (4, 9)
    pillar_m: tuple[float, float] = (0.3, 0.6)
    """Each side of a pillar's footprint."""
    short_walls: tuple[int, int] = (1, 3)
    short_wall_m: tuple[float, float] = (0.8, 1.8)
    """Length of a short wall."""
    thickness_m: float = 0.1
    """Thickness of a short wall."""
    across_at: tuple[float, float] = (0.35, 0.65)
    """Where the first short wall's middle stands, as a share of the way from the start."""
    across_turn_deg: float = 30.0
    """Most the first short wall turns away from square across the start–target line."""
    gap_m: float = 0.9
    """Least clear gap between two obstacles, and between an obstacle and the hall's walls."""
    keep_clear_m: float = 0.8
    """Least distance of an obstacle from the start and from the target."""
    end_m: float = 0.8
    """Distance of the start and the target from their end walls."""
    tries: int = 40
    """Placements tried for one obstacle before it is left out."""


def _distance(point: np.ndarray, corners: np.ndarray) -> float:
    """Distance from ``point`` to a convex polygon (corners counter-clockwise); 0 inside."""
    edges = np.roll(corners, -1, axis=0) - corners
    offsets = point - corners
    if np.all(edges[:, 0] * offsets[:, 1] - edges[:, 1] * offsets[:, 0] >= 0):
        return 0.0
    t = np.clip(np.einsum("ij,ij->i", offsets, edges) / np.einsum("ij,ij->i", edges, edges),
                0.0, 1.0)
    return float(np.min(np.linalg.norm(offsets - t[:, None] * edges, axis=1)))


def draw_pillars(rng: np.random.Generator, settings: PillarsSettings = PillarsSettings()
                 ) -> LayoutPlan:
    """One hall of pillars drawn with ``rng``."""
    size = (round(rng.uniform(*settings.length_m), 2), round(rng.uniform(*settings.width_m), 2))
    frame = Frame.drawn(rng, size)
    end = settings.end_m
    start = (end, round(rng.uniform(end, size[1] - end), 2))
    target = (size[0] - end, round(rng.uniform(end, size[1] - end), 2))
    ends = (np.asarray(start), np.asarray(target))
    heading = math.degrees(math.atan2(target[1] - start[1], target[0] - start[0]))
    placed: list[tuple[Point, Point, float]] = []
    corners: list[tuple[np.ndarray, np.ndarray, float]] = []
    """The placed footprints, each with its centre and circumscribed radius."""
    lo = WALL_HALF_M + settings.gap_m

    def fits(shape: np.ndarray) -> bool:
        # Two obstacles whose circumscribed circles are gap_m apart need no closer look.
        centre, radius = shape.mean(axis=0), np.linalg.norm(shape[0] - shape[2]) / 2
        return (shape[:, 0].min() >= lo and shape[:, 0].max() <= size[0] - lo
                and shape[:, 1].min() >= lo and shape[:, 1].max() <= size[1] - lo
                and all(np.linalg.norm(centre - point) - radius >= settings.keep_clear_m
                        or _distance(point, shape) >= settings.keep_clear_m
                        for point in ends)
                and all(np.linalg.norm(centre - c) - radius - r >= settings.gap_m
                        or gap(shape, other) >= settings.gap_m
                        for other, c, r in corners))

    def place(draw) -> None:
        for _ in range(settings.tries):
            centre, box, yaw = draw()
            shape = footprint(centre, box, yaw)
            if fits(shape):
                placed.append((centre, box, yaw))
                corners.append((shape, shape.mean(axis=0),
                                float(np.linalg.norm(shape[0] - shape[2]) / 2)))
                return

    def across() -> tuple[Point, Point, float]:
        share = rng.uniform(*settings.across_at)
        centre = (round(start[0] + share * (target[0] - start[0]), 2),
                  round(start[1] + share * (target[1] - start[1]), 2))
        turn = rng.uniform(-settings.across_turn_deg, settings.across_turn_deg)
        return (centre, (round(rng.uniform(*settings.short_wall_m), 2), settings.thickness_m),
                round(heading + 90 + turn) % 180)

    def anywhere(sides: Point) -> tuple[Point, Point, float]:
        centre = (round(rng.uniform(lo, size[0] - lo), 2), round(rng.uniform(lo, size[1] - lo), 2))
        return centre, sides, int(rng.integers(180))

    short_walls = int(rng.integers(settings.short_walls[0], settings.short_walls[1] + 1))
    place(across)
    for _ in range(short_walls - 1):
        place(lambda: anywhere((round(rng.uniform(*settings.short_wall_m), 2),
                                settings.thickness_m)))
    walls_placed = len(placed)
    for _ in range(int(rng.integers(settings.pillars[0], settings.pillars[1] + 1))):
        place(lambda: anywhere((round(rng.uniform(*settings.pillar_m), 2),
                                round(rng.uniform(*settings.pillar_m), 2))))
    walls = WallList(rng, frame)
    walls.rectangle(size)
    for centre, box, yaw in placed:
        walls.box(centre, box, yaw)
    description = (f"A {size[0]:.2f} x {size[1]:.2f} m hall with "
                   f"{counted(len(placed) - walls_placed, 'pillar')} and "
                   f"{counted(walls_placed, 'short wall')}, each passable on every side.")
    return LayoutPlan(start=(*frame.point(start), frame.angle(round(heading))),
                      target=frame.point(target), walls=tuple(walls.entries),
                      description=description)

"""What the families share: a draw as a plan in the scenario file's terms, the walls it lists,
the frame that turns and mirrors a drawn hall, and the gap between two footprints.

Lengths are in metres and angles in degrees, as in a scenario file. Every coordinate a family
writes is rounded to the millimetre (:func:`mm`), so that the files read well.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

WALL_TEXTURES = ("noise", "checker")
"""The textures a wall is drawn from, uniformly (never ``flat``: the optical flow needs texture)."""
WALL_HALF_M = 0.05
"""Half the thickness of every wall a family draws (the scenario format's default, 0.1 m);
a segment wall reaches this far past its end points."""
DEFAULT_TEXTURE = "noise"
"""The texture of ``wall_defaults``; a wall of it does not name it."""

Point = tuple[float, float]


def mm(value: float) -> float:
    """``value`` rounded to the millimetre, with −0 written as 0."""
    return round(float(value), 3) + 0.0


def counted(count: int, noun: str, plural: str | None = None) -> str:
    """``count`` and ``noun``, the noun in the plural (``plural``, else ``noun + "s"``)
    unless the count is one: ``1 door``, ``2 doors``."""
    return f"{count} {noun if count == 1 else plural or noun + 's'}"


@dataclass(frozen=True)
class LayoutPlan:
    """One draw of a family: where the robot starts, the target, the walls."""

    start: tuple[float, float, float]
    """x (m), y (m) and yaw (degrees) of the nominal start."""
    target: Point
    walls: tuple[dict[str, Any], ...]
    """The wall entries of a scenario file (segments, boxes, arcs)."""
    description: str
    needs_trap: bool = False
    """Whether the draw is kept only if the greedy descent from the start sticks (the maze's
    trap on the straight way)."""


@dataclass(frozen=True)
class Frame:
    """A turn by ``quarter_turns`` × 90° after a mirror in x (if ``mirror``), then a shift:
    one of the eight symmetries of a rectangle, laid back onto the positive quadrant."""

    quarter_turns: int = 0
    mirror: bool = False
    shift: Point = (0.0, 0.0)

    @classmethod
    def drawn(cls, rng: np.random.Generator, size: Point) -> Frame:
        """A symmetry drawn uniformly, shifted so that the rectangle [0, w] × [0, h] of
        ``size`` lands on [0, ·] × [0, ·] again."""
        frame = cls(quarter_turns=int(rng.integers(4)), mirror=bool(rng.integers(2)))
        corners = [frame.point(p) for p in ((0, 0), (size[0], 0), (0, size[1]), size)]
        return cls(frame.quarter_turns, frame.mirror,
                   (-min(p[0] for p in corners), -min(p[1] for p in corners)))

    def point(self, p: Point) -> Point:
        """A point of the drawn hall in the frame, rounded to the millimetre."""
        x, y = (-p[0], p[1]) if self.mirror else (p[0], p[1])
        for _ in range(self.quarter_turns % 4):
            x, y = -y, x
        return (mm(x + self.shift[0]), mm(y + self.shift[1]))

    def angle(self, degrees: float) -> float:
        """A direction (degrees) in the frame, in [0, 360)."""
        turned = (180.0 - degrees if self.mirror else degrees) + 90.0 * self.quarter_turns
        return round(turned % 360.0, 3)


class WallList:
    """The wall entries of a plan, each with a texture drawn from :data:`WALL_TEXTURES`,
    placed through a :class:`Frame`."""

    def __init__(self, rng: np.random.Generator, frame: Frame | None = None):
        self.rng = rng
        self.frame = frame or Frame()
        self.entries: list[dict[str, Any]] = []

    def _add(self, entry: dict[str, Any]) -> None:
        texture = WALL_TEXTURES[int(self.rng.integers(len(WALL_TEXTURES)))]
        if texture != DEFAULT_TEXTURE:
            entry["texture"] = texture
        self.entries.append(entry)

    def segment(self, a: Point, b: Point) -> None:
        """A straight wall from ``a`` to ``b``; nothing if they are the same point."""
        a, b = self.frame.point(a), self.frame.point(b)
        if a != b:
            self._add({"from": list(a), "to": list(b)})

    def polyline(self, points: list[Point]) -> None:
        """Segments joining consecutive ``points``."""
        for a, b in itertools.pairwise(points):
            self.segment(a, b)

    def rectangle(self, size: Point) -> None:
        """The four walls round [0, w] × [0, h]: a closed hall."""
        w, h = size
        self.polyline([(0.0, 0.0), (w, 0.0), (w, h), (0.0, h), (0.0, 0.0)])

    def box(self, center: Point, size: Point, yaw_deg: float) -> None:
        """A box (pillar or short wall) of full ``size`` turned by ``yaw_deg``."""
        entry: dict[str, Any] = {"center": list(self.frame.point(center)),
                                 "size": [mm(size[0]), mm(size[1])]}
        yaw = self.frame.angle(yaw_deg)
        if yaw:
            entry["yaw_deg"] = yaw
        self._add(entry)

    def arc(self, center: Point, radius: float, start_deg: float, end_deg: float,
            pieces: int) -> None:
        """An arc of ``pieces`` straight walls from ``start_deg`` to ``end_deg``."""
        start, end = self.frame.angle(start_deg), self.frame.angle(end_deg)
        # Keep the arc's sweep (at most a half turn) when the frame wraps an angle past 360.
        if end - start > 180:
            end -= 360.0
        elif start - end > 180:
            end += 360.0
        self._add({"arc": {"center": list(self.frame.point(center)), "radius": mm(radius),
                           "start_deg": start, "end_deg": end, "pieces": pieces}})


def footprint(center: Point, size: Point, yaw_deg: float) -> np.ndarray:
    """The four corners (4, 2) of a box of full ``size`` at ``center`` turned by ``yaw_deg``."""
    c, s = math.cos(math.radians(yaw_deg)), math.sin(math.radians(yaw_deg))
    half = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * np.asarray(size) / 2
    return np.asarray(center) + half @ np.array([[c, s], [-s, c]])


def _overlap(a: np.ndarray, b: np.ndarray) -> bool:
    """Whether two convex polygons overlap (separating axis test on their edge normals)."""
    for poly in (a, b):
        edges = np.roll(poly, -1, axis=0) - poly
        for normal in np.column_stack((-edges[:, 1], edges[:, 0])):
            pa, pb = a @ normal, b @ normal
            if pa.max() < pb.min() or pb.max() < pa.min():
                return False
    return True


def _corner_to_edge(points: np.ndarray, poly: np.ndarray) -> float:
    """Least distance from any of ``points`` (n, 2) to any edge of ``poly`` (m, 2)."""
    a = poly[None, :, :]
    edge = np.roll(poly, -1, axis=0)[None, :, :] - a
    offset = points[:, None, :] - a
    t = np.clip((offset * edge).sum(-1) / (edge * edge).sum(-1), 0.0, 1.0)
    return float(np.linalg.norm(offset - t[..., None] * edge, axis=-1).min())


def gap(a: np.ndarray, b: np.ndarray) -> float:
    """The clear distance between two convex polygons (corners (n, 2)); 0 where they overlap."""
    if _overlap(a, b):
        return 0.0
    return min(_corner_to_edge(a, b), _corner_to_edge(b, a))

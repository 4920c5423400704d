"""The ``corridor`` family: one closed corridor with turns left and right, square or rounded,
and dead ends off it.

The corridor's centre line runs from the start's end cap through ``turns`` right-angle turns
to the target's end cap, along the axes (its first heading one of the four, drawn). Each
turn turns left or right (drawn evenly) and is rounded with ``arc_share``: its outer wall a
quarter circle of radius ``width`` round the inner corner (an ``arc`` wall of the file), so
the corridor keeps its width through the turn. A square turn has, with ``stub_share``, a dead
end straight ahead: the corridor goes on past the turn for a stub's length and stops, so
that a robot driving straight meets a dead end where it should turn. Side branches are dead
ends too: a gap in one side wall that opens into a short closed stub.

The width is drawn so that the centre line fits ``centreline_budget_m`` with the shortest
legs (the widest allowed is the smaller of ``width_m``'s top and what that budget leaves);
where the drawn legs do not fit, their lengths beyond the shortest are shrunk by one factor
until they do. The budget keeps the shortest path, which cuts the turns' inner corners,
within the reach rule's time share. A draw whose corridor would cross itself is refused
(None); a dead end with no room is left out (a stub), or tried elsewhere and left out after
``branch_tries`` (a side branch).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from evofql.world.layouts.geometry import WALL_HALF_M, LayoutPlan, Point, WallList, counted, mm

_HEADINGS = ((1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0))
"""Unit vectors of the headings 0–3 (east, north, west, south): heading k is 90k degrees."""


@dataclass(frozen=True)
class CorridorSettings:
    """The ranges a corridor is drawn from (lengths in metres)."""

    width_m: tuple[float, float] = (1.2, 2.0)
    """Width of the corridor (between the walls' centre lines)."""
    turns: tuple[int, int] = (2, 5)
    """Number of right-angle turns."""
    arc_share: float = 0.5
    """Chance that a turn is rounded (its outer wall an arc) rather than square."""
    arc_pieces: int = 6
    """Straight pieces of a rounded turn's outer wall."""
    stub_share: float = 0.5
    """Chance that a square turn has a dead end straight ahead."""
    end_leg_m: tuple[float, float] = (1.5, 3.0)
    """Length of the first and the last leg, from the end cap to the edge of the nearest
    turn's square (the square the corridor's width makes at a turn)."""
    leg_m: tuple[float, float] = (0.5, 2.5)
    """Length of a leg between two turns' squares."""
    centreline_budget_m: float = 10.5
    """Longest centre line from the start to the target."""
    end_offset_m: float = 0.6
    """Distance of the start (the axle) and of the target from their end caps."""
    branches: tuple[int, int] = (1, 2)
    """Number of side branches tried."""
    branch_width_m: tuple[float, float] = (1.0, 1.3)
    """Width of a side branch between its walls' centre lines (clear: a wall's thickness
    less); a stub straight ahead has the corridor's width."""
    dead_end_m: tuple[float, float] = (0.8, 1.5)
    """Length of a dead end: a side branch or a stub straight ahead."""
    branch_margin_m: float = 0.1
    """Least distance of a side branch's mouth from a turn's square or an end cap."""
    branch_tries: int = 10
    separation_m: float = 0.1
    """Least gap between the outer faces of two parts of the corridor that do not join."""


@dataclass(frozen=True)
class _Part:
    """A straight part of the corridor (a leg or a dead end) as the axis-aligned box round its
    walls' outer faces."""

    lo: Point
    hi: Point

    @classmethod
    def spanning(cls, a: np.ndarray, b: np.ndarray, half_width: float) -> _Part:
        """The box from ``a`` to ``b`` (on one axis), ``half_width`` to either side."""
        side = half_width * (np.abs(b - a) == 0)
        lo, hi = np.minimum(a, b) - side, np.maximum(a, b) + side
        return cls((float(lo[0]), float(lo[1])), (float(hi[0]), float(hi[1])))

    def apart(self, other: _Part, separation: float) -> bool:
        return (self.hi[0] + separation <= other.lo[0] or other.hi[0] + separation <= self.lo[0]
                or self.hi[1] + separation <= other.lo[1]
                or other.hi[1] + separation <= self.lo[1])


@dataclass(frozen=True)
class _Branch:
    """A side branch: a gap in one side wall of a leg, into a closed stub."""

    leg: int
    side: int
    """+1 for the left wall (seen along the leg), −1 for the right."""
    along_m: float
    """Distance of the mouth's middle from the leg's first point."""
    width_m: float
    length_m: float


@dataclass(frozen=True)
class _Shape:
    """The corridor's centre line and its turns."""

    points: list[np.ndarray]
    """The start's cap, the turn points, the target's cap."""
    headings: list[int]
    """Heading (0–3) of each leg."""
    bends: list[int]
    """+1 for a left turn, −1 for a right one."""
    rounded: list[bool]
    half: float
    """Half the width."""

    def direction(self, leg: int) -> np.ndarray:
        return np.array(_HEADINGS[self.headings[leg]])

    def leg_part(self, leg: int) -> _Part:
        """Leg ``leg`` with the squares of the turns at its ends (or its caps)."""
        last = len(self.points) - 2
        return _Part.spanning(
            self.points[leg] - (self.half if leg else WALL_HALF_M) * self.direction(leg),
            self.points[leg + 1] + (self.half if leg < last else WALL_HALF_M)
            * self.direction(leg), self.half + WALL_HALF_M)


def _lengths(rng: np.random.Generator, settings: CorridorSettings, turns: int
             ) -> tuple[float, list[float], float, float]:
    """Width, the legs between turns' squares, the first and the last leg (to the cm),
    fitted to the budget."""
    e_lo, l_lo = settings.end_leg_m[0], settings.leg_m[0]
    offsets = 2 * settings.end_offset_m
    widest = (settings.centreline_budget_m - 2 * e_lo + offsets - (turns - 1) * l_lo) / turns
    width = round(rng.uniform(settings.width_m[0],
                              max(settings.width_m[0], min(settings.width_m[1], widest))), 2)
    ends = rng.uniform(*settings.end_leg_m, size=2)
    legs = rng.uniform(*settings.leg_m, size=turns - 1)
    spare = float((ends - e_lo).sum() + (legs - l_lo).sum())
    centreline = float(ends.sum() + legs.sum()) - offsets + turns * width
    if centreline > settings.centreline_budget_m and spare > 0:
        factor = max(0.0, 1 - (centreline - settings.centreline_budget_m) / spare)
        ends, legs = e_lo + factor * (ends - e_lo), l_lo + factor * (legs - l_lo)
    return width, [round(float(v), 2) for v in legs], *(round(float(v), 2) for v in ends)


def draw_corridor(rng: np.random.Generator, settings: CorridorSettings = CorridorSettings()
                  ) -> LayoutPlan | None:
    """One corridor drawn with ``rng``; None where it would cross itself."""
    turns = int(rng.integers(settings.turns[0], settings.turns[1] + 1))
    width, legs, first, last = _lengths(rng, settings, turns)
    half = width / 2
    bends = [int(v) for v in rng.choice([-1, 1], size=turns)]
    rounded = [bool(v) for v in rng.random(turns) < settings.arc_share]
    headings = [int(rng.integers(4))]
    for bend in bends:
        headings.append((headings[-1] + bend) % 4)
    points = [np.zeros(2)]
    for k, length in enumerate([first + half, *(v + width for v in legs), last + half]):
        points.append(points[-1] + length * np.array(_HEADINGS[headings[k]]))
    shape = _Shape(points, headings, bends, rounded, half)
    parts = [shape.leg_part(k) for k in range(turns + 1)]
    if not all(parts[i].apart(parts[j], settings.separation_m)
               for i in range(len(parts)) for j in range(i + 2, len(parts))):
        return None
    stubs, boxes = _stubs(rng, settings, shape, parts)
    branches = _branches(rng, settings, shape, parts, boxes)
    walls = WallList(rng)
    for side in (1, -1):
        walls.polyline(_side(shape, stubs, branches, side, walls, settings.arc_pieces))
    for end, k in ((points[0], 0), (points[-1], turns)):
        normal = np.array(_HEADINGS[(headings[k] + 1) % 4])
        walls.segment(tuple(end + half * normal), tuple(end - half * normal))
    start = points[0] + settings.end_offset_m * shape.direction(0)
    target = points[-1] - settings.end_offset_m * shape.direction(turns)
    lefts = sum(b == 1 for b in bends)
    description = (f"A corridor {width:.2f} m wide with {turns} turns ({lefts} left, "
                   f"{turns - lefts} right; {sum(rounded)} rounded), "
                   f"{counted(len(stubs), 'dead end')} straight ahead at a turn and "
                   f"{counted(len(branches), 'side branch', 'side branches')}.")
    return LayoutPlan(start=(mm(start[0]), mm(start[1]), 90.0 * headings[0]),
                      target=(mm(target[0]), mm(target[1])), walls=tuple(walls.entries),
                      description=description)


def _stubs(rng: np.random.Generator, settings: CorridorSettings, shape: _Shape,
           parts: list[_Part]) -> tuple[dict[int, float], list[_Part]]:
    """The dead ends straight ahead that found room: turn index → length, and their boxes."""
    stubs: dict[int, float] = {}
    boxes: list[_Part] = []
    for turn, rounded in enumerate(shape.rounded):
        length = round(rng.uniform(*settings.dead_end_m), 2)
        if rounded or rng.random() >= settings.stub_share:
            continue
        forward = shape.direction(turn)
        mouth = shape.points[turn + 1] + shape.half * forward
        box = _Part.spanning(mouth, mouth + (length + WALL_HALF_M) * forward,
                             shape.half + WALL_HALF_M)
        others = [p for i, p in enumerate(parts) if i not in (turn, turn + 1)] + boxes
        if all(box.apart(p, settings.separation_m) for p in others):
            stubs[turn] = length
            boxes.append(box)
    return stubs, boxes


def _branches(rng: np.random.Generator, settings: CorridorSettings, shape: _Shape,
              parts: list[_Part], boxes: list[_Part]) -> list[_Branch]:
    """The side branches that found room, each clear of every part it does not open on."""
    placed: list[_Branch] = []
    legs, half = len(shape.points) - 1, shape.half
    for _ in range(int(rng.integers(settings.branches[0], settings.branches[1] + 1))):
        for _ in range(settings.branch_tries):
            leg, side = int(rng.integers(legs)), int(rng.choice([-1, 1]))
            width = round(rng.uniform(*settings.branch_width_m), 2)
            length = round(rng.uniform(*settings.dead_end_m), 2)
            span = float(np.linalg.norm(shape.points[leg + 1] - shape.points[leg]))
            keep = settings.branch_margin_m + width / 2
            lo = keep + (WALL_HALF_M if leg == 0 else half)
            hi = span - keep - (WALL_HALF_M if leg == legs - 1 else half)
            if lo > hi:
                continue
            along = round(rng.uniform(lo, hi), 2)
            forward = shape.direction(leg)
            normal = side * np.array([-forward[1], forward[0]])
            mouth = shape.points[leg] + along * forward + half * normal
            box = _Part.spanning(mouth, mouth + (length + WALL_HALF_M) * normal,
                                 width / 2 + WALL_HALF_M)
            others = [p for i, p in enumerate(parts) if i != leg] + boxes
            if all(box.apart(p, settings.separation_m) for p in others):
                placed.append(_Branch(leg, side, along, width, length))
                boxes.append(box)
                break
    return placed


def _side(shape: _Shape, stubs: dict[int, float], branches: list[_Branch], side: int,
          walls: WallList, pieces: int) -> list[Point]:
    """The corners of one side wall (+1 left, −1 right) from the start's cap to the target's,
    with the dead ends' detours; each rounded turn's arc is added to ``walls``, with the
    corners before it, and the corners after it are returned."""
    half = shape.half

    def normal(k: int) -> np.ndarray:
        return np.array(_HEADINGS[(k + side) % 4])

    corners: list[Point] = [tuple(shape.points[0] + half * normal(shape.headings[0]))]
    for leg in range(len(shape.points) - 1):
        k = shape.headings[leg]
        forward = shape.direction(leg)
        for branch in sorted((b for b in branches if b.leg == leg and b.side == side),
                             key=lambda b: b.along_m):
            mouth = shape.points[leg] + branch.along_m * forward + half * normal(k)
            out = branch.length_m * normal(k)
            edge = branch.width_m / 2 * forward
            corners += [tuple(mouth - edge), tuple(mouth - edge + out), tuple(mouth + edge + out),
                        tuple(mouth + edge)]
        if leg == len(shape.bends):
            corners.append(tuple(shape.points[-1] + half * normal(k)))
            break
        turn, bend = shape.points[leg + 1], shape.bends[leg]
        if bend == side:  # the inner side: one corner
            corners.append(tuple(turn + half * (normal(k) + normal(k + bend))))
        elif leg in stubs:  # the outer side goes on straight to the stub's end and back
            end = turn + (half + stubs[leg]) * forward
            corners += [tuple(end + half * normal(k)), tuple(end - half * normal(k)),
                        tuple(turn + half * forward - half * normal(k))]
        elif not shape.rounded[leg]:
            corners.append(tuple(turn + half * (normal(k) + normal(k + bend))))
        else:  # the outer wall of a rounded turn: a quarter circle round the inner corner
            inner = turn - half * (normal(k) + normal(k + bend))
            corners.append(tuple(inner + 2 * half * normal(k)))
            walls.polyline(corners)
            walls.arc(tuple(inner), 2 * half, 90.0 * (k + side), 90.0 * (k + side + bend),
                      pieces)
            corners = [tuple(inner + 2 * half * normal(k + bend))]
    return corners

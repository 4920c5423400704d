"""Layouts made from a family and a seed: drawn, held to the generator's rules, measured and
named, as a :class:`~evofql.world.scenario.Scenario` and as the text of its scenario file.

**Draws.** Draw ``k`` of (family, seed) is the family's draw function run with
``numpy.random.default_rng([zlib.crc32(family), seed, k])``, so that it depends on nothing
else (not on other layouts drawn before, nor on the order of :data:`FAMILIES`). Draw 0 is
tried first; a draw that breaks a rule is followed by the next, at most
``LayoutSettings.max_draws`` in all (a ``RuntimeError`` after that, which the tests over many
seeds of each family never meet). **The rules** a kept draw meets:

1. the family's own (a corridor that would cross itself, a door with no place: refused);
2. the start is clear: the robot's body, grown by ``start_margin_m``, overlaps no wall at the
   nominal start nor at the jitter's extremes (the centre and eight points round the rim of
   the ``jitter_xy_m`` disc, each at the nominal yaw and at ± ``jitter_yaw_deg``);
3. the target is reachable (a finite shortest path ℓ, :func:`evofql.world.metrics.
   shortest_path_length`) and the time part of the reach rule holds: ℓ at a1's speed is at
   most ``ReachRule.max_time_share`` of the ``time_limit_s`` limit
   (:mod:`evofql.world.scenario_checks`);
4. the layout is closed: the free space reachable from the start does not touch the edge of
   the occupancy grid;
5. a maze only: the greedy descent from the start sticks (``LayoutPlan.needs_trap``).

The greedy share of the reach rule is measured and recorded but not required: where the
straight way leads into walls (mazes most of all) it falls below 50 %, and that is the point.

Every layout has the time limit, the start jitter and the target radius of
:class:`LayoutSettings` and the success rule ``disc``. Its file carries the record
(``generated:``, :class:`~evofql.world.scenario.LayoutRecord`) and a comment header with the
same figures.
"""

from __future__ import annotations

import dataclasses
import difflib
import functools
import math
import zlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from evofql.world.layouts.corridor import draw_corridor
from evofql.world.layouts.geometry import DEFAULT_TEXTURE, WALL_HALF_M, LayoutPlan
from evofql.world.layouts.maze import draw_maze
from evofql.world.layouts.pillars import draw_pillars
from evofql.world.layouts.rooms import draw_rooms
from evofql.world.layouts.splits import checked_split, describe_splits, split_of
from evofql.world.metrics import shortest_path_length
from evofql.world.robot import Pose
from evofql.world.scenario import LayoutRecord, Scenario, parse_scenario
from evofql.world.scenario_checks import ReachRule, greedy_descent_map
from evofql.world.scenario_writer import layout_data, scenario_text

FAMILIES: tuple[str, ...] = ("corridor", "rooms", "pillars", "maze")
"""The layout families, each with a module of its own in :mod:`evofql.world.layouts`."""
_DRAW: dict[str, Callable[[np.random.Generator], LayoutPlan | None]] = {
    "corridor": draw_corridor, "rooms": draw_rooms, "pillars": draw_pillars, "maze": draw_maze,
}
CACHE_SIZE = 256
"""Most layouts :func:`generate_layout` keeps in memory."""


@dataclass(frozen=True)
class LayoutSettings:
    """What every generated layout shares, and how hard the generator tries."""

    time_limit_s: float = 120.0
    """The paper's time limit (simulated seconds)."""
    target_radius_m: float = 0.3
    """Radius of the target disc; success is the robot's centre inside it (rule ``disc``)."""
    jitter_xy_m: float = 0.1
    """``start.jitter.xy_m``: radius of the disc each attempt's start is drawn from."""
    jitter_yaw_deg: float = 10.0
    """``start.jitter.yaw_deg``: half-width of each attempt's yaw offset."""
    start_margin_m: float = 0.05
    """How far the body keeps from the walls at the start and its jitter's extremes."""
    max_draws: int = 50
    """Most draws tried for one (family, seed)."""
    rule: ReachRule = field(default_factory=ReachRule)
    """The reach rule whose time share the layout keeps."""


SETTINGS = LayoutSettings()
"""The settings every layout is generated with."""


def checked_family(family: str) -> str:
    """``family``, or a one-line ``ValueError`` naming the nearest family."""
    if family not in FAMILIES:
        near = difflib.get_close_matches(str(family), FAMILIES, n=1, cutoff=0.5)
        hint = f"; did you mean '{near[0]}'?" if near else ""
        raise ValueError(f"unknown layout family {family!r}{hint} "
                         f"(families: {', '.join(FAMILIES)})")
    return family


def checked_seed(seed: int) -> int:
    """``seed`` as an int, or a one-line ``ValueError`` if it is no integer or in no split."""
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer):
        raise ValueError(f"a layout seed must be an integer, got {seed!r}")
    if split_of(int(seed)) is None:
        raise ValueError(f"layout seed {seed} is in no split ({describe_splits()})")
    return int(seed)


def layout_name(family: str, seed: int) -> str:
    """The name of a generated layout, e.g. ``corridor-2000017``."""
    return f"{checked_family(family)}-{checked_seed(seed)}"


def _start_is_clear(scenario: Scenario, settings: LayoutSettings) -> bool:
    """Rule 2: the body clear of the walls at the start and the jitter's extremes."""
    start = scenario.start
    reach = settings.jitter_xy_m + 1.0
    near = tuple(w for w in scenario.walls
                 if math.dist(w.center, (start.x, start.y)) <= reach + (w.length + w.thickness) / 2)
    nearby = dataclasses.replace(scenario, walls=near)
    yaws = [start.yaw + math.radians(d)
            for d in (0.0, -settings.jitter_yaw_deg, settings.jitter_yaw_deg)]
    radius = settings.jitter_xy_m
    offsets = [(0.0, 0.0)] + [(radius * math.cos(a), radius * math.sin(a))
                              for a in np.arange(8) * math.pi / 4]
    return all(nearby.body_clear_of_walls(Pose(start.x + dx, start.y + dy, yaw),
                                          margin_m=settings.start_margin_m)
               for dx, dy in offsets for yaw in yaws)


def _record(scenario: Scenario, family: str, seed: int, draw: int, needs_trap: bool,
            settings: LayoutSettings) -> LayoutRecord | None:
    """The record of a draw that keeps rules 3–5, measured as
    :func:`~evofql.world.scenario_checks.check_reach` measures; None for one that breaks one."""
    shortest = shortest_path_length(scenario)
    time_share = shortest / settings.rule.speed_m_s / scenario.time_limit_s
    if not math.isfinite(shortest) or time_share > settings.rule.max_time_share:
        return None
    descent = greedy_descent_map(scenario)
    free = descent.free
    if free[0].any() or free[-1].any() or free[:, 0].any() or free[:, -1].any():
        return None
    cell = (round((scenario.start.x - descent.origin[0]) / descent.grid_m),
            round((scenario.start.y - descent.origin[1]) / descent.grid_m))
    trapped = not bool(descent.reaches_goal[cell])
    if needs_trap and not trapped:
        return None
    return LayoutRecord(family=family, seed=seed, split=split_of(seed), draw=draw,
                        shortest_path_m=shortest, time_share=time_share,
                        greedy_share=descent.share, start_trapped=trapped)


def _file_data(name: str, plan: LayoutPlan, settings: LayoutSettings) -> dict[str, Any]:
    """The scenario file's mapping of a plan, without its record."""
    x, y, yaw = plan.start
    return {
        "name": name,
        "description": plan.description,
        "time_limit_s": settings.time_limit_s,
        "start": {"x": x, "y": y, "yaw_deg": yaw,
                  "jitter": {"xy_m": settings.jitter_xy_m, "yaw_deg": settings.jitter_yaw_deg}},
        "target": {"x": plan.target[0], "y": plan.target[1],
                   "radius": settings.target_radius_m},
        "success": {"rule": "disc"},
        "wall_defaults": {"thickness": 2 * WALL_HALF_M, "height": 0.5,
                          "texture": DEFAULT_TEXTURE},
        "walls": list(plan.walls),
    }


def _header(record: LayoutRecord, settings: LayoutSettings) -> str:
    rule = settings.rule
    from_start = ("sticks before the goal (a trap)" if record.start_trapped
                  else "reaches the goal")
    return "\n".join([
        f"A generated layout (evofql.world.layouts): family {record.family}, seed "
        f"{record.seed}, split {record.split}, draw {record.draw}.",
        f"`evofql generate {record.family} --seed {record.seed} --out DIR` writes this file "
        "again.",
        f"Shortest path {record.shortest_path_m:.2f} m = "
        f"{record.shortest_path_m / rule.speed_m_s:.0f} s at a1's {rule.speed_m_s:.3f} m/s = "
        f"{record.time_share:.0%} of the {settings.time_limit_s:g} s limit "
        f"(rule: at most {rule.max_time_share:.0%}).",
        f"Greedy descent of the distance to the target reaches the goal from "
        f"{record.greedy_share:.0%} of the free space;",
        f"from the start it {from_start}.",
    ])


def make_layout(family: str, seed: int, settings: LayoutSettings = SETTINGS
                ) -> tuple[Scenario, str]:
    """The layout of (``family``, ``seed``) and the text of its scenario file, made afresh
    (the module docstring says how); :func:`generate_layout` keeps the layouts it made.

    Raises
    ------
    ValueError
        For an unknown family or a seed in no split (one line).
    """
    family, seed = checked_family(family), checked_seed(seed)
    name, source = layout_name(family, seed), f"generated {family} seed {seed}"
    for draw in range(settings.max_draws):
        rng = np.random.default_rng([zlib.crc32(family.encode("ascii")), seed, draw])
        plan = _DRAW[family](rng)
        if plan is None:
            continue
        data = _file_data(name, plan, settings)
        scenario = parse_scenario(data, source, name)
        if not _start_is_clear(scenario, settings):
            continue
        record = _record(scenario, family, seed, draw, plan.needs_trap, settings)
        if record is None:
            continue
        walls = data.pop("walls")
        data.update(generated=layout_data(record), walls=walls)
        return (dataclasses.replace(scenario, layout=record),
                scenario_text(data, _header(record, settings)))
    raise RuntimeError(f"{name}: none of {settings.max_draws} draws kept the layout rules")


@functools.lru_cache(maxsize=CACHE_SIZE, typed=True)
def generate_layout(family: str, seed: int) -> Scenario:
    """The layout of (``family``, ``seed``): the same pair gives an equal scenario, named
    :func:`layout_name`, with its :class:`~evofql.world.scenario.LayoutRecord` as
    ``layout``. Kept in memory (the last :data:`CACHE_SIZE`; ``cache_clear()`` forgets),
    keyed by the arguments' types too, so that ``True`` is refused, not taken for seed 1.

    Raises
    ------
    ValueError
        For an unknown family or a seed in no split of
        :data:`~evofql.world.layouts.splits.SPLITS` (one line).
    """
    return make_layout(family, seed)[0]


def layout_yaml(family: str, seed: int) -> str:
    """The text of the scenario file of (``family``, ``seed``), its figures in a comment
    header; :func:`~evofql.world.scenario.load_scenario` reads it back to
    :func:`generate_layout`'s scenario (but for ``source``, the file's path)."""
    return make_layout(family, seed)[1]


def draw_layout(families: Sequence[str], split: str, rng: np.random.Generator) -> Scenario:
    """A layout drawn with ``rng`` alone: a family uniformly from ``families``, then a seed
    uniformly from ``SPLITS[split]``."""
    families = tuple(checked_family(f) for f in families)
    if not families:
        raise ValueError(f"name at least one layout family ({', '.join(FAMILIES)})")
    seeds = checked_split(split)
    family = families[int(rng.integers(len(families)))]
    return generate_layout(family, seeds[int(rng.integers(len(seeds)))])


def suite_layouts(split: str, per_family: int = 25) -> list[tuple[str, int]]:
    """The fixed suite of ``split``: the first ``per_family`` seeds of the split for each
    family, family by family in the order of :data:`FAMILIES`."""
    seeds = checked_split(split)
    if isinstance(per_family, bool) or not isinstance(per_family, int) \
            or not 1 <= per_family <= len(seeds):
        raise ValueError(f"per_family must be an integer from 1 to {len(seeds)}, "
                         f"got {per_family!r}")
    return [(family, seed) for family in FAMILIES for seed in seeds[:per_family]]


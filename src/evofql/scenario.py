"""Scenarios as data: walls, the robot's start, the target, the success rule, the time limit.

The paper's three scenarios (Section IV, Fig. 7) ship as YAML files beside this module
(``curve``, ``s-curve``, ``maze``); a user's own file is accepted wherever a name is. The
format, key by key (lengths in metres, angles in degrees)::

    name: curve                      # optional; defaults to the file's stem
    description: free text           # optional
    time_limit_s: 120                # simulated seconds before an attempt is truncated
    start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
    target: {x: 4.0, y: 4.0, radius: 0.3}
    success: {rule: disc}            # or {rule: fraction, fraction: 0.1}
    wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}   # optional
    walls:
      - {from: [0, -0.8], to: [2, -0.8]}                       # a straight segment
      - {center: [1, 1], size: [0.4, 0.4], yaw_deg: 30}        # a box (size = full x, y)
      - {arc: {center: [2, 2], radius: 2.8, start_deg: 270, end_deg: 360, pieces: 10}}

Every wall may also set ``thickness``, ``height`` and ``texture`` (``noise``, ``checker``
or ``flat``; optical flow needs texture, so ``flat`` walls are nearly invisible
to it). Success ``disc`` means the robot's centre is inside the target disc; ``fraction``
means within that fraction of the initial distance to the target (the paper's rule for
scenario 3).

Loading validates everything: an unknown key is rejected with the nearest valid key
suggested, and a bad value names the file, the key and the reason (:class:`ScenarioError`).
"""

from __future__ import annotations

import difflib
import itertools
import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from evofql.robot import Pose

TEXTURES = ("noise", "checker", "flat")
SUCCESS_RULES = ("disc", "fraction")
BUILTIN_NAMES = ("curve", "s-curve", "maze")


class ScenarioError(ValueError):
    """A scenario file that cannot be used; the message names the file, key and reason."""


@dataclass(frozen=True)
class Wall:
    """A wall as a box standing on the floor: centre, full length along its yaw, thickness."""

    center: tuple[float, float]
    length: float
    thickness: float
    yaw: float
    """radians"""
    height: float
    texture: str

    def corners(self) -> list[tuple[float, float]]:
        """The four corners of the wall's footprint, counter-clockwise."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        hl, ht = self.length / 2, self.thickness / 2
        return [
            (self.center[0] + c * dx - s * dy, self.center[1] + s * dx + c * dy)
            for dx, dy in ((-hl, -ht), (hl, -ht), (hl, ht), (-hl, ht))
        ]


@dataclass(frozen=True)
class Target:
    x: float
    y: float
    radius: float

    @property
    def position(self) -> tuple[float, float]:
        return (self.x, self.y)


@dataclass(frozen=True)
class Scenario:
    """A validated scenario; build one with :func:`load_scenario`."""

    name: str
    description: str
    source: str
    """Where it was loaded from (a built-in name or a file path)."""
    time_limit_s: float
    start: Pose
    target: Target
    success_rule: str
    success_fraction: float
    walls: tuple[Wall, ...]

    def is_success(self, distance_to_target: float, initial_distance: float) -> bool:
        """The scenario's success rule applied to the robot's current distance to the target."""
        if self.success_rule == "disc":
            return distance_to_target <= self.target.radius
        return distance_to_target <= self.success_fraction * initial_distance

    def bounds(self, margin: float = 0.5) -> tuple[float, float, float, float]:
        """(xmin, xmax, ymin, ymax) around the walls, start and target, plus a margin."""
        xs = [p[0] for w in self.walls for p in w.corners()] + [self.start.x, self.target.x]
        ys = [p[1] for w in self.walls for p in w.corners()] + [self.start.y, self.target.y]
        return min(xs) - margin, max(xs) + margin, min(ys) - margin, max(ys) + margin


_TOP_KEYS = {
    "name", "description", "time_limit_s", "start", "target", "success", "wall_defaults",
    "walls",
}
_REQUIRED_TOP = ("start", "target", "walls")
_START_KEYS = {"x", "y", "yaw_deg"}
_TARGET_KEYS = {"x", "y", "radius"}
_SUCCESS_KEYS = {"rule", "fraction"}
_STYLE_KEYS = {"thickness", "height", "texture"}
_SEGMENT_KEYS = {"from", "to"} | _STYLE_KEYS
_BOX_KEYS = {"center", "size", "yaw_deg"} | _STYLE_KEYS
_ARC_KEYS = {"arc"} | _STYLE_KEYS
_ARC_INNER_KEYS = {"center", "radius", "start_deg", "end_deg", "pieces"}
_DEFAULT_STYLE = {"thickness": 0.1, "height": 0.5, "texture": "noise"}


class _Reader:
    """Validation helpers that know the file being read, for messages that name it."""

    def __init__(self, source: str):
        self.source = source

    def fail(self, key: str, reason: str) -> ScenarioError:
        return ScenarioError(f"{self.source}: {key}: {reason}")

    def mapping(self, value: Any, key: str, allowed: set[str]) -> dict[str, Any]:
        if not isinstance(value, dict):
            raise self.fail(key, f"expected a mapping, got {type(value).__name__}")
        for name in value:
            if name not in allowed:
                near = difflib.get_close_matches(str(name), sorted(allowed), n=1, cutoff=0.5)
                hint = f"; did you mean '{near[0]}'?" if near else ""
                where = f"{key}.{name}" if key else str(name)
                raise self.fail(where, f"unknown key{hint} (valid: {', '.join(sorted(allowed))})")
        return value

    def number(self, value: Any, key: str, *, positive: bool = False) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.fail(key, f"expected a number, got {value!r}")
        if not math.isfinite(value):
            raise self.fail(key, f"must be finite, got {value!r}")
        if positive and value <= 0:
            raise self.fail(key, f"must be > 0, got {value!r}")
        return float(value)

    def point(self, value: Any, key: str) -> tuple[float, float]:
        if not isinstance(value, list | tuple) or len(value) != 2:
            raise self.fail(key, f"expected a point [x, y], got {value!r}")
        return (self.number(value[0], f"{key}[0]"), self.number(value[1], f"{key}[1]"))

    def required(self, mapping: dict[str, Any], name: str, key: str) -> Any:
        if name not in mapping:
            raise self.fail(f"{key}.{name}" if key else name, "missing required key")
        return mapping[name]


def _style(reader: _Reader, raw: dict[str, Any], defaults: dict[str, Any], key: str):
    thickness = reader.number(raw.get("thickness", defaults["thickness"]), f"{key}.thickness",
                              positive=True)
    height = reader.number(raw.get("height", defaults["height"]), f"{key}.height", positive=True)
    texture = raw.get("texture", defaults["texture"])
    if texture not in TEXTURES:
        near = difflib.get_close_matches(str(texture), TEXTURES, n=1)
        hint = f"; did you mean '{near[0]}'?" if near else ""
        raise reader.fail(f"{key}.texture", f"unknown texture {texture!r}{hint} "
                          f"(valid: {', '.join(TEXTURES)})")
    return thickness, height, texture


def _segment_wall(a, b, thickness, height, texture, reader, key) -> Wall:
    length = math.hypot(b[0] - a[0], b[1] - a[1])
    if length <= 0:
        raise reader.fail(key, "a wall segment needs two different end points")
    # Extend by the thickness so that consecutive segments close their corners.
    return Wall(center=((a[0] + b[0]) / 2, (a[1] + b[1]) / 2), length=length + thickness,
                thickness=thickness, yaw=math.atan2(b[1] - a[1], b[0] - a[0]),
                height=height, texture=texture)


def _walls(reader: _Reader, raw_walls: Any, defaults: dict[str, Any]) -> tuple[Wall, ...]:
    if not isinstance(raw_walls, list) or not raw_walls:
        raise reader.fail("walls", "expected a non-empty list of walls")
    walls: list[Wall] = []
    for index, raw in enumerate(raw_walls):
        key = f"walls[{index}]"
        if not isinstance(raw, dict):
            raise reader.fail(key, f"expected a mapping, got {type(raw).__name__}")
        if "arc" in raw:
            raw = reader.mapping(raw, key, _ARC_KEYS)
            arc = reader.mapping(raw["arc"], f"{key}.arc", _ARC_INNER_KEYS)
            center = reader.point(reader.required(arc, "center", f"{key}.arc"), f"{key}.arc.center")
            radius = reader.number(reader.required(arc, "radius", f"{key}.arc"),
                                   f"{key}.arc.radius", positive=True)
            start = reader.number(reader.required(arc, "start_deg", f"{key}.arc"),
                                  f"{key}.arc.start_deg")
            end = reader.number(reader.required(arc, "end_deg", f"{key}.arc"), f"{key}.arc.end_deg")
            pieces = arc.get("pieces", 8)
            if isinstance(pieces, bool) or not isinstance(pieces, int) or pieces < 1:
                raise reader.fail(f"{key}.arc.pieces", f"expected an integer >= 1, got {pieces!r}")
            style = _style(reader, raw, defaults, key)
            angles = [math.radians(start + (end - start) * k / pieces) for k in range(pieces + 1)]
            points = [(center[0] + radius * math.cos(t), center[1] + radius * math.sin(t))
                      for t in angles]
            walls += [_segment_wall(p, q, *style, reader, key)
                      for p, q in itertools.pairwise(points)]
        elif "from" in raw or "to" in raw:
            raw = reader.mapping(raw, key, _SEGMENT_KEYS)
            a = reader.point(reader.required(raw, "from", key), f"{key}.from")
            b = reader.point(reader.required(raw, "to", key), f"{key}.to")
            walls.append(_segment_wall(a, b, *_style(reader, raw, defaults, key), reader, key))
        elif "center" in raw or "size" in raw:
            raw = reader.mapping(raw, key, _BOX_KEYS)
            center = reader.point(reader.required(raw, "center", key), f"{key}.center")
            size = reader.point(reader.required(raw, "size", key), f"{key}.size")
            if min(size) <= 0:
                raise reader.fail(f"{key}.size", f"both sides must be > 0, got {list(size)}")
            _, height, texture = _style(reader, raw, defaults, key)
            yaw = math.radians(reader.number(raw.get("yaw_deg", 0.0), f"{key}.yaw_deg"))
            walls.append(Wall(center=center, length=size[0], thickness=size[1], yaw=yaw,
                              height=height, texture=texture))
        else:
            raise reader.fail(key, "a wall is a segment (from, to), a box (center, size) "
                              f"or an arc (arc); got keys {sorted(raw)}")
    return tuple(walls)


def parse_scenario(data: Any, source: str, default_name: str) -> Scenario:
    """Validate the parsed contents of a scenario file; ``source`` names it in errors."""
    reader = _Reader(source)
    top = reader.mapping(data, "", _TOP_KEYS)
    for name in _REQUIRED_TOP:
        reader.required(top, name, "")
    start = reader.mapping(top["start"], "start", _START_KEYS)
    target = reader.mapping(top["target"], "target", _TARGET_KEYS)
    success = reader.mapping(top.get("success", {"rule": "disc"}), "success", _SUCCESS_KEYS)
    rule = success.get("rule", "disc")
    if rule not in SUCCESS_RULES:
        raise reader.fail("success.rule", f"expected one of {', '.join(SUCCESS_RULES)}, "
                          f"got {rule!r}")
    fraction = reader.number(success.get("fraction", 0.1), "success.fraction", positive=True)
    if rule == "fraction" and fraction >= 1:
        raise reader.fail("success.fraction", f"must be < 1, got {fraction!r}")
    defaults = dict(_DEFAULT_STYLE)
    defaults.update(reader.mapping(top.get("wall_defaults", {}), "wall_defaults", _STYLE_KEYS))
    name = top.get("name", default_name)
    if not isinstance(name, str) or not name:
        raise reader.fail("name", f"expected a non-empty string, got {name!r}")
    return Scenario(
        name=name,
        description=str(top.get("description", "")),
        source=source,
        time_limit_s=reader.number(top.get("time_limit_s", 120.0), "time_limit_s", positive=True),
        start=Pose(
            x=reader.number(reader.required(start, "x", "start"), "start.x"),
            y=reader.number(reader.required(start, "y", "start"), "start.y"),
            yaw=math.radians(reader.number(start.get("yaw_deg", 0.0), "start.yaw_deg")),
        ),
        target=Target(
            x=reader.number(reader.required(target, "x", "target"), "target.x"),
            y=reader.number(reader.required(target, "y", "target"), "target.y"),
            radius=reader.number(target.get("radius", 0.3), "target.radius", positive=True),
        ),
        success_rule=rule,
        success_fraction=fraction,
        walls=_walls(reader, top["walls"], defaults),
    )


def load_scenario(name_or_path: str | Path) -> Scenario:
    """Load a built-in scenario by name (``curve``, ``s-curve``, ``maze``) or a YAML file."""
    text_name = str(name_or_path)
    if text_name in BUILTIN_NAMES:
        resource = resources.files("evofql.scenarios").joinpath(f"{text_name}.yaml")
        return parse_scenario(yaml.safe_load(resource.read_text()), text_name, text_name)
    path = Path(name_or_path)
    if not path.is_file():
        near = difflib.get_close_matches(text_name, BUILTIN_NAMES, n=1)
        hint = f" Did you mean '{near[0]}'?" if near else ""
        raise ScenarioError(f"{text_name}: no such scenario file, and not a built-in scenario "
                            f"({', '.join(BUILTIN_NAMES)}).{hint}")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as error:
        raise ScenarioError(f"{path}: not valid YAML: {error}") from error
    return parse_scenario(data, str(path), path.stem)

"""Scenarios as data: walls, the robot's start, the target, the success rule, the time limit.

The paper's three scenarios (Section IV, Fig. 7) ship as YAML files beside this module
(``curve``, ``s-curve``, ``maze``); a user's own file is accepted wherever a name is. The
format, key by key (lengths in metres, angles in degrees)::

    name: curve                      # optional; defaults to the file's stem
    description: free text           # optional
    time_limit_s: 120                # simulated seconds before an attempt is truncated
    start: {x: 0.0, y: 0.0, yaw_deg: 0.0,
            jitter: {xy_m: 0.1, yaw_deg: 10}}   # optional; both keys default to 0
    target: {x: 4.0, y: 4.0, radius: 0.3}
    success: {rule: disc}            # or {rule: fraction, fraction: 0.1}
    wall_defaults: {thickness: 0.1, height: 0.5, texture: noise}   # optional
    generated: {family: maze, seed: 17, split: train, draw: 0, shortest_path_m: 7.3,
                time_share: 0.31, greedy_share: 0.42, start_trapped: true}   # optional
    walls:
      - {from: [0, -0.8], to: [2, -0.8]}                       # a straight segment
      - {center: [1, 1], size: [0.4, 0.4], yaw_deg: 30}        # a box (size = full x, y)
      - {arc: {center: [2, 2], radius: 2.8, start_deg: 270, end_deg: 360, pieces: 10}}

Every wall may also set ``thickness``, ``height`` and ``texture`` (``noise``, ``checker``
or ``flat``; optical flow needs texture, so ``flat`` walls are nearly invisible
to it). Success ``disc`` means the robot's centre is inside the target disc; ``fraction``
means within that fraction of the initial distance to the target (the paper's rule for
scenario 3).

``generated`` is written by the layout generator (:mod:`evofql.world.layouts`) and read
into :attr:`Scenario.layout` (a :class:`LayoutRecord`): which family and seed made the file,
and the reach figures measured when it was made. A scenario without it is not generated.

``start.jitter`` spreads the start pose of each attempt (:meth:`Scenario.start_pose`): the
position is drawn uniformly over the disc of radius ``xy_m`` around the nominal start (uniform
in area, not in radius) and the yaw uniformly in [−``yaw_deg``, +``yaw_deg``] around the
nominal yaw; a draw whose body would overlap a wall is redrawn.

Loading validates everything: an unknown key is rejected with the nearest valid key
suggested, and a bad value names the file, the key and the reason (:class:`ScenarioError`).
So does a file that cannot be used at all (missing, a directory, not UTF-8, not YAML): every
failure is one line that starts with the file's name. YAML is read with the safe loader only.
Numbers must be finite and at most :data:`MAX_MAGNITUDE` in size.
"""

from __future__ import annotations

import difflib
import itertools
import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from evofql.world.robot import BODY_CENTER_X_M, BODY_SIZE_M, Pose

TEXTURES = ("noise", "checker", "flat")
SUCCESS_RULES = ("disc", "fraction")
BUILTIN_NAMES = ("curve", "s-curve", "maze")
MAX_MAGNITUDE = 1e5
"""Largest absolute value a number in a scenario file may take (metres, degrees, seconds)."""
MAX_ARC_PIECES = 1000
"""Most straight pieces one arc may be split into."""
MAX_START_DRAWS = 100
"""How many jittered start poses :meth:`Scenario.start_pose` draws before it gives up."""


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


def _boxes_overlap(a: Wall, b: Wall) -> bool:
    """Whether two footprints overlap (separating axis test on their four edge normals);
    touching edges count as overlap."""
    corners_a, corners_b = np.asarray(a.corners()), np.asarray(b.corners())
    for yaw in (a.yaw, b.yaw):
        for axis in ((math.cos(yaw), math.sin(yaw)), (-math.sin(yaw), math.cos(yaw))):
            pa, pb = corners_a @ axis, corners_b @ axis
            if pa.max() < pb.min() or pb.max() < pa.min():
                return False
    return True


@dataclass(frozen=True)
class Target:
    x: float
    y: float
    radius: float

    @property
    def position(self) -> tuple[float, float]:
        return (self.x, self.y)


@dataclass(frozen=True)
class StartJitter:
    """How far each attempt's start may differ from the nominal one (``start.jitter``)."""

    xy_m: float = 0.0
    """Radius of the disc the start position is drawn from, uniformly in area."""
    yaw_deg: float = 0.0
    """Half-width of the uniform interval the yaw offset is drawn from."""


@dataclass(frozen=True)
class LayoutRecord:
    """How a generated layout was made and measured (the file's ``generated`` key)."""

    family: str
    """The layout family (``evofql.world.layouts.FAMILIES``)."""
    seed: int
    split: str
    """The split of seeds the seed lies in (``evofql.world.layouts.SPLITS``)."""
    draw: int
    """Which draw of (family, seed) kept the generator's rules, 0 for the first."""
    shortest_path_m: float
    """ℓ from the nominal start to the goal region (``metrics.shortest_path_length``)."""
    time_share: float
    """ℓ driven at a1's speed, as a share (0–1) of the time limit (``check_reach``)."""
    greedy_share: float
    """Share (0–1) of the reachable free space whose greedy descent of the straight-line
    distance reaches the goal (``check_reach``)."""
    start_trapped: bool
    """Whether the greedy descent from the nominal start's cell sticks before the goal."""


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
    jitter: StartJitter = StartJitter()
    layout: LayoutRecord | None = None
    """How the layout generator made it; None for a scenario that is not generated."""

    def start_pose(self, rng: np.random.Generator | None = None) -> Pose:
        """The start of an attempt: nominal without ``rng``, else drawn by ``start.jitter``.

        With an ``rng`` the position is ``start + r (cos φ, sin φ)`` with
        ``r = xy_m √u``, ``u ~ U[0, 1)`` and ``φ ~ U[0, 2π)`` (uniform over the disc), and
        the yaw is ``start.yaw + δ`` with ``δ ~ U[−yaw_deg, +yaw_deg]``. A pose whose body
        would overlap a wall is drawn again, at most :data:`MAX_START_DRAWS` times.

        Raises
        ------
        ScenarioError
            If no draw is clear of the walls.
        """
        if rng is None:
            return self.start
        for _ in range(MAX_START_DRAWS):
            radius = self.jitter.xy_m * math.sqrt(rng.random())
            angle = rng.uniform(0.0, 2 * math.pi)
            yaw = math.radians(rng.uniform(-self.jitter.yaw_deg, self.jitter.yaw_deg))
            pose = Pose(x=self.start.x + radius * math.cos(angle),
                        y=self.start.y + radius * math.sin(angle), yaw=self.start.yaw + yaw)
            if self.body_clear_of_walls(pose):
                return pose
        raise ScenarioError(f"{self.source}: start.jitter: no start pose clear of the walls in "
                            f"{MAX_START_DRAWS} draws (xy_m={self.jitter.xy_m:g}, "
                            f"yaw_deg={self.jitter.yaw_deg:g})")

    def body_clear_of_walls(self, pose: Pose, *, margin_m: float = 0.0) -> bool:
        """Whether the robot's body box (``robot.BODY_SIZE_M``) at ``pose``, grown by
        ``margin_m`` on every side, overlaps no wall."""
        body = Wall(center=(pose.x + BODY_CENTER_X_M * math.cos(pose.yaw),
                            pose.y + BODY_CENTER_X_M * math.sin(pose.yaw)),
                    length=BODY_SIZE_M[0] + 2 * margin_m,
                    thickness=BODY_SIZE_M[1] + 2 * margin_m, yaw=pose.yaw,
                    height=BODY_SIZE_M[2], texture="flat")
        return not any(_boxes_overlap(body, wall) for wall in self.walls)

    def goal_radius_m(self) -> float:
        """Distance to the target within which the success rule holds, from the nominal start."""
        if self.success_rule == "disc":
            return self.target.radius
        return self.success_fraction * self.start.distance_to(self.target.position)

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
    "generated", "walls",
}
_REQUIRED_TOP = ("start", "target", "walls")
_START_KEYS = {"x", "y", "yaw_deg", "jitter"}
_JITTER_KEYS = {"xy_m", "yaw_deg"}
_TARGET_KEYS = {"x", "y", "radius"}
_SUCCESS_KEYS = {"rule", "fraction"}
_STYLE_KEYS = {"thickness", "height", "texture"}
_SEGMENT_KEYS = {"from", "to"} | _STYLE_KEYS
_BOX_KEYS = {"center", "size", "yaw_deg"} | _STYLE_KEYS
_ARC_KEYS = {"arc"} | _STYLE_KEYS
_ARC_INNER_KEYS = {"center", "radius", "start_deg", "end_deg", "pieces"}
_GENERATED_KEYS = {"family", "seed", "split", "draw", "shortest_path_m", "time_share",
                   "greedy_share", "start_trapped"}
_DEFAULT_STYLE = {"thickness": 0.1, "height": 0.5, "texture": "noise"}


def _clip(text: str) -> str:
    """``text`` cut to a readable length for a one-line message."""
    return text if len(text) <= 60 else text[:57] + "..."


def _short(value: Any) -> str:
    """``repr(value)``, cut to a readable length."""
    return _clip(repr(value))


class _Reader:
    """Validation helpers that know the file being read, for messages that name it."""

    def __init__(self, source: str):
        self.source = source

    def fail(self, key: str, reason: str) -> ScenarioError:
        return ScenarioError(f"{self.source}: {key}: {reason}" if key
                             else f"{self.source}: {reason}")

    def mapping(self, value: Any, key: str, allowed: set[str]) -> dict[str, Any]:
        if not isinstance(value, dict):
            where = "" if key else " at the top level"
            raise self.fail(key, f"expected a mapping{where}, got {type(value).__name__}")
        for name in value:
            if name not in allowed:
                near = difflib.get_close_matches(str(name), sorted(allowed), n=1, cutoff=0.5)
                hint = f"; did you mean '{near[0]}'?" if near else ""
                text = name if isinstance(name, str) and name.isprintable() else repr(name)
                where = f"{key}.{text}" if key else text
                raise self.fail(_clip(where),
                                f"unknown key{hint} (valid: {', '.join(sorted(allowed))})")
        return value

    def number(self, value: Any, key: str, *, positive: bool = False,
               non_negative: bool = False) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.fail(key, f"expected a number, got {_short(value)}")
        if isinstance(value, float) and not math.isfinite(value):
            raise self.fail(key, f"must be finite, got {value!r}")
        if abs(value) > MAX_MAGNITUDE:
            raise self.fail(key, f"must be at most {MAX_MAGNITUDE:g} in size, got {_short(value)}")
        if positive and value <= 0:
            raise self.fail(key, f"must be > 0, got {value!r}")
        if non_negative and value < 0:
            raise self.fail(key, f"must be >= 0, got {value!r}")
        return float(value)

    def point(self, value: Any, key: str) -> tuple[float, float]:
        if not isinstance(value, list | tuple) or len(value) != 2:
            raise self.fail(key, f"expected a point [x, y], got {_short(value)}")
        return (self.number(value[0], f"{key}[0]"), self.number(value[1], f"{key}[1]"))

    def required(self, mapping: dict[str, Any], name: str, key: str) -> Any:
        if name not in mapping:
            raise self.fail(f"{key}.{name}" if key else name, "missing required key")
        return mapping[name]

    def count(self, value: Any, key: str) -> int:
        """A whole number >= 0 (not a bool)."""
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            raise self.fail(key, f"expected an integer >= 0, got {_short(value)}")
        return value

    def text(self, value: Any, key: str) -> str:
        """A non-empty printable string."""
        if not isinstance(value, str) or not value or not value.isprintable():
            raise self.fail(key, f"expected a non-empty printable string, got {_short(value)}")
        return value

    def share(self, value: Any, key: str) -> float:
        """A number from 0 to 1."""
        number = self.number(value, key, non_negative=True)
        if number > 1:
            raise self.fail(key, f"must be <= 1, got {number:g}")
        return number


def _style(reader: _Reader, raw: dict[str, Any], defaults: dict[str, Any], key: str):
    thickness = reader.number(raw.get("thickness", defaults["thickness"]), f"{key}.thickness",
                              positive=True)
    height = reader.number(raw.get("height", defaults["height"]), f"{key}.height", positive=True)
    texture = raw.get("texture", defaults["texture"])
    if texture not in TEXTURES:
        near = difflib.get_close_matches(str(texture), TEXTURES, n=1)
        hint = f"; did you mean '{near[0]}'?" if near else ""
        raise reader.fail(f"{key}.texture", f"unknown texture {_short(texture)}{hint} "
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
            if (isinstance(pieces, bool) or not isinstance(pieces, int)
                    or not 1 <= pieces <= MAX_ARC_PIECES):
                raise reader.fail(f"{key}.arc.pieces", "expected an integer from 1 to "
                                  f"{MAX_ARC_PIECES}, got {_short(pieces)}")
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
                              f"or an arc (arc); got keys {_short(sorted(map(str, raw)))}")
    return tuple(walls)


def _layout(reader: _Reader, raw: Any) -> LayoutRecord:
    """The ``generated`` mapping, every key required."""
    raw = reader.mapping(raw, "generated", _GENERATED_KEYS)
    values = {name: reader.required(raw, name, "generated") for name in sorted(_GENERATED_KEYS)}
    trapped = values["start_trapped"]
    if not isinstance(trapped, bool):
        raise reader.fail("generated.start_trapped", f"expected true or false, got "
                          f"{_short(trapped)}")
    return LayoutRecord(
        family=reader.text(values["family"], "generated.family"),
        seed=reader.count(values["seed"], "generated.seed"),
        split=reader.text(values["split"], "generated.split"),
        draw=reader.count(values["draw"], "generated.draw"),
        shortest_path_m=reader.number(values["shortest_path_m"], "generated.shortest_path_m",
                                      positive=True),
        time_share=reader.number(values["time_share"], "generated.time_share", positive=True),
        greedy_share=reader.share(values["greedy_share"], "generated.greedy_share"),
        start_trapped=trapped,
    )


def parse_scenario(data: Any, source: str, default_name: str) -> Scenario:
    """Validate the parsed contents of a scenario file; ``source`` names it in errors."""
    reader = _Reader(source)
    top = reader.mapping(data, "", _TOP_KEYS)
    for name in _REQUIRED_TOP:
        reader.required(top, name, "")
    start = reader.mapping(top["start"], "start", _START_KEYS)
    jitter = reader.mapping(start.get("jitter", {}), "start.jitter", _JITTER_KEYS)
    jitter_yaw = reader.number(jitter.get("yaw_deg", 0.0), "start.jitter.yaw_deg",
                               non_negative=True)
    if jitter_yaw > 180:
        raise reader.fail("start.jitter.yaw_deg", f"must be <= 180, got {jitter_yaw:g}")
    target = reader.mapping(top["target"], "target", _TARGET_KEYS)
    success = reader.mapping(top.get("success", {"rule": "disc"}), "success", _SUCCESS_KEYS)
    rule = success.get("rule", "disc")
    if rule not in SUCCESS_RULES:
        raise reader.fail("success.rule", f"expected one of {', '.join(SUCCESS_RULES)}, "
                          f"got {_short(rule)}")
    fraction = reader.number(success.get("fraction", 0.1), "success.fraction", positive=True)
    if rule == "fraction" and fraction >= 1:
        raise reader.fail("success.fraction", f"must be < 1, got {fraction!r}")
    defaults = dict(_DEFAULT_STYLE)
    defaults.update(reader.mapping(top.get("wall_defaults", {}), "wall_defaults", _STYLE_KEYS))
    name = top.get("name", default_name)
    if (not isinstance(name, str) or not name or not name.isprintable()
            or any(sep in name for sep in "/\\")):
        raise reader.fail("name", "expected a non-empty printable string without / or \\, "
                          f"got {_short(name)}")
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
        jitter=StartJitter(
            xy_m=reader.number(jitter.get("xy_m", 0.0), "start.jitter.xy_m", non_negative=True),
            yaw_deg=jitter_yaw,
        ),
        layout=_layout(reader, top["generated"]) if "generated" in top else None,
    )


def _read_text(path: Path) -> str:
    """The file's text, or a :class:`ScenarioError` naming it and why it cannot be read."""
    if not path.exists():
        near = difflib.get_close_matches(str(path), BUILTIN_NAMES, n=1)
        hint = f" Did you mean '{near[0]}'?" if near else ""
        raise ScenarioError(f"{path}: no such scenario file, and not a built-in scenario "
                            f"({', '.join(BUILTIN_NAMES)}).{hint}")
    if path.is_dir():
        raise ScenarioError(f"{path}: is a directory, not a scenario file")
    try:
        data = path.read_bytes()
    except OSError as error:
        raise ScenarioError(f"{path}: cannot be read: {error.strerror or error}") from error
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as error:
        raise ScenarioError(f"{path}: not UTF-8 text (byte 0x{data[error.start]:02x} at "
                            f"position {error.start})") from error


def _parse_yaml(text: str, source: str) -> Any:
    """``yaml.safe_load`` (never the full loader), with every failure as one line."""
    try:
        return yaml.safe_load(text)
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        reason = " ".join(str(error.problem or error.context or "").split())
        raise ScenarioError(f"{source}: not valid YAML{where}: {reason}") from error
    except yaml.YAMLError as error:
        raise ScenarioError(f"{source}: not valid YAML: {' '.join(str(error).split())}"
                            ) from error
    except RecursionError as error:
        raise ScenarioError(f"{source}: not valid YAML: nested too deeply") from error


def load_scenario(name_or_path: str | Path) -> Scenario:
    """Load a built-in scenario by name (``curve``, ``s-curve``, ``maze``) or a YAML file.

    Raises
    ------
    ScenarioError
        For any file that does not make a valid scenario; the one-line message starts with
        the file's name and says why.
    """
    text_name = str(name_or_path)
    if text_name in BUILTIN_NAMES:
        resource = resources.files("evofql.world.scenarios").joinpath(f"{text_name}.yaml")
        return parse_scenario(_parse_yaml(resource.read_text(encoding="utf-8"), text_name),
                              text_name, text_name)
    path = Path(name_or_path)
    return parse_scenario(_parse_yaml(_read_text(path), str(path)), str(path), path.stem)

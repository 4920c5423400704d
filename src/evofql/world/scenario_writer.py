"""Scenarios written as scenario files: YAML text that :func:`~evofql.world.scenario.load_scenario`
reads back to an equal :class:`~evofql.world.scenario.Scenario`.

Two steps. :func:`scenario_data` turns a ``Scenario`` into the mapping of a file (the format of
:mod:`evofql.world.scenario`); :func:`scenario_text` lays any such mapping out as the shipped
files are laid out: one key per line, each value in flow style, one wall per line, an
optional comment header. :func:`scenario_yaml` is both.

A loaded ``Scenario`` keeps its walls as boxes (centre, length, thickness, yaw in radians), not
as the segments and arcs of its file, so :func:`scenario_data` writes each wall as a box whose
``yaw_deg`` the loader turns back into the very same yaw, or, where no number of degrees
does (the yaw of about one segment in ten, an ``atan2`` of its ends), as a segment whose ends
the loader turns back into the very same wall. Numbers are written with Python's ``repr``,
which YAML reads back to the same float. So the round trip is exact: the loaded scenario
equals the written one in every field but ``source`` (the path it was loaded from).
"""

from __future__ import annotations

import itertools
import math
from collections import Counter
from typing import Any

import yaml

from evofql.world.scenario import LayoutRecord, Scenario, Wall

_ULP_STEPS = (0, -1, 1, -2, 2)
"""Steps, in units in the last place, tried around a written number to find the one that
reads back exactly."""


def _exact_degrees(radians: float) -> float | None:
    """The float ``d`` of shortest ``repr`` with ``math.radians(d) == radians`` (what the
    loader computes), or None where there is none."""
    degrees = math.degrees(radians)
    exact = [d for d in (_nudged(degrees, step) for step in _ULP_STEPS)
             if math.radians(d) == radians]
    return min(exact, key=lambda d: len(repr(d))) if exact else None


def _nudged(value: float, steps: int) -> float:
    """``value`` moved ``steps`` floats up (or down, for a negative count)."""
    towards = math.inf if steps > 0 else -math.inf
    for _ in range(abs(steps)):
        value = math.nextafter(value, towards)
    return value


def _segment_ends(wall: Wall) -> tuple[list[float], list[float]] | None:
    """Ends ``from``, ``to`` of a segment the loader turns into exactly ``wall`` (centre the
    ends' midpoint, length their distance plus the thickness, yaw the ``atan2`` of their
    difference), found within two floats of the ideal ends; None where none is."""
    half = (wall.length - wall.thickness) / 2
    if half <= 0:
        return None
    dx, dy = half * math.cos(wall.yaw), half * math.sin(wall.yaw)
    (cx, cy) = wall.center
    ideal = (cx - dx, cy - dy, cx + dx, cy + dy)
    for steps in itertools.product(_ULP_STEPS, repeat=4):
        ax, ay, bx, by = (_nudged(v, k) for v, k in zip(ideal, steps, strict=True))
        if ((ax + bx) / 2 == cx and (ay + by) / 2 == cy
                and math.atan2(by - ay, bx - ax) == wall.yaw
                and math.hypot(bx - ax, by - ay) + wall.thickness == wall.length):
            return [ax, ay], [bx, by]
    return None


def _wall_entry(wall: Wall, defaults: dict[str, Any], index: int) -> dict[str, Any]:
    """The file's entry for ``wall``: a box where the yaw is written exactly in degrees, else
    a segment; a ``ValueError`` for a wall that neither form reads back to."""
    degrees = _exact_degrees(wall.yaw)
    if degrees is not None:
        entry: dict[str, Any] = {"center": list(wall.center),
                                 "size": [wall.length, wall.thickness]}
        if wall.yaw != 0:
            entry["yaw_deg"] = degrees
    else:
        ends = _segment_ends(wall)
        if ends is None:
            raise ValueError(f"walls[{index}]: a yaw of {wall.yaw!r} rad can be written "
                             "neither in degrees nor as a segment's ends")
        entry = {"from": ends[0], "to": ends[1]}
        if wall.thickness != defaults["thickness"]:
            entry["thickness"] = wall.thickness
    for key in ("height", "texture"):
        if getattr(wall, key) != defaults[key]:
            entry[key] = getattr(wall, key)
    return entry


def layout_data(record: LayoutRecord) -> dict[str, Any]:
    """The ``generated`` mapping of ``record``, in the order of the record's fields."""
    return {"family": record.family, "seed": record.seed, "split": record.split,
            "draw": record.draw, "shortest_path_m": record.shortest_path_m,
            "time_share": record.time_share, "greedy_share": record.greedy_share,
            "start_trapped": record.start_trapped}


def scenario_data(scenario: Scenario) -> dict[str, Any]:
    """The mapping of a scenario file that loads to ``scenario`` (except its ``source``).

    Raises
    ------
    ValueError
        For a start yaw no number of degrees reads back to, or a wall neither a box nor a
        segment does (neither happens for a scenario loaded from a file or generated).
    """
    start_degrees = _exact_degrees(scenario.start.yaw)
    if start_degrees is None:
        raise ValueError(f"start: a yaw of {scenario.start.yaw!r} rad cannot be written "
                         "in degrees exactly")
    start: dict[str, Any] = {"x": scenario.start.x, "y": scenario.start.y,
                             "yaw_deg": start_degrees}
    if scenario.jitter.xy_m or scenario.jitter.yaw_deg:
        start["jitter"] = {"xy_m": scenario.jitter.xy_m, "yaw_deg": scenario.jitter.yaw_deg}
    success: dict[str, Any] = {"rule": scenario.success_rule}
    if scenario.success_rule == "fraction" or scenario.success_fraction != 0.1:
        success["fraction"] = scenario.success_fraction
    defaults = {key: Counter(getattr(w, key) for w in scenario.walls).most_common(1)[0][0]
                for key in ("thickness", "height", "texture")}
    data: dict[str, Any] = {"name": scenario.name}
    if scenario.description:
        data["description"] = scenario.description
    data.update({
        "time_limit_s": scenario.time_limit_s,
        "start": start,
        "target": {"x": scenario.target.x, "y": scenario.target.y,
                   "radius": scenario.target.radius},
        "success": success,
        "wall_defaults": defaults,
    })
    if scenario.layout is not None:
        data["generated"] = layout_data(scenario.layout)
    data["walls"] = [_wall_entry(wall, defaults, index)
                     for index, wall in enumerate(scenario.walls)]
    return data


def _flow(value: Any) -> str:
    """``value`` as one line of flow-style YAML."""
    return yaml.safe_dump(value, default_flow_style=True, width=math.inf,
                          sort_keys=False).strip()


def scenario_text(data: dict[str, Any], header: str = "") -> str:
    """The YAML text of the scenario file mapping ``data``: ``header`` as comment lines, then
    one line per key, mappings in flow style, and one line per wall."""
    lines = [f"# {line}".rstrip() for line in header.splitlines()]
    for key, value in data.items():
        if key == "walls":
            lines.append("walls:")
            lines += [f"  - {_flow(wall)}" for wall in value]
        elif isinstance(value, dict):
            lines.append(f"{key}: {_flow(value)}")
        else:
            lines.append(yaml.safe_dump({key: value}, width=math.inf, sort_keys=False,
                                        allow_unicode=True).strip())
    return "\n".join(lines) + "\n"


def scenario_yaml(scenario: Scenario, header: str = "") -> str:
    """``scenario`` as the text of a scenario file (:func:`scenario_data`,
    :func:`scenario_text`)."""
    return scenario_text(scenario_data(scenario), header)

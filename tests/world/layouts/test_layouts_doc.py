"""docs/layouts.md says what the code does: every settings table lists every setting of its
class with its default, the splits table the splits, and the rule's figures the rule's."""

import ast
import dataclasses
import inspect
import re
from pathlib import Path

import pytest

from evofql.world.layouts import SPLITS, generate_layout, suite_layouts
from evofql.world.layouts.corridor import CorridorSettings
from evofql.world.layouts.generation import SETTINGS, LayoutSettings
from evofql.world.layouts.maze import MazeSettings
from evofql.world.layouts.pillars import PillarsSettings
from evofql.world.layouts.rooms import RoomsSettings
from evofql.world.scenario_checks import ReachRule

DOC = (Path(__file__).parents[3] / "docs" / "layouts.md").read_text(encoding="utf-8")


def table_after(title: str) -> list[list[str]]:
    """The cells of the rows of the first table after the line that starts with ``title``."""
    lines = DOC[DOC.index(f"\n{title}") + 1:].splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("|"))
    rows = []
    for line in lines[start + 2:]:
        if not line.startswith("|"):
            break
        rows.append([cell.strip() for cell in line.strip("|").split("|")])
    return rows


@pytest.mark.parametrize("settings", [LayoutSettings, CorridorSettings, RoomsSettings,
                                      PillarsSettings, MazeSettings])
def test_each_settings_table_lists_every_setting_with_its_default(settings):
    rows = table_after(f"`{settings.__name__}`")
    documented = {name.strip("`"): ast.literal_eval(value.strip("`")) for name, value, _ in rows}
    defaults = {f.name: getattr(settings(), f.name) for f in dataclasses.fields(settings)
                if f.name != "rule"}
    assert documented == defaults


def test_the_splits_table_gives_the_splits():
    rows = table_after("| split |")
    documented = {}
    for name, seeds, _ in rows:
        first, last = re.fullmatch(r"(\d+) – (\d+)", seeds).groups()
        documented[name.strip("`")] = range(int(first), int(last) + 1)
    assert documented == SPLITS
    assert inspect.signature(suite_layouts).parameters["per_family"].default == 25
    assert "per_family=25" in DOC


def test_the_rules_figures_are_the_rules():
    rule = SETTINGS.rule
    assert rule == ReachRule()
    longest = rule.max_time_share * SETTINGS.time_limit_s * rule.speed_m_s
    assert (f"a1's {rule.speed_m_s:.3f} m/s, takes at most {rule.max_time_share:.0%} "
            f"of the {SETTINGS.time_limit_s:g} s limit, so ℓ is at most {longest:.2f} m"
            ).replace("%", " %") in " ".join(DOC.split())
    assert f"falls below {rule.min_greedy_share:.0%}".replace("%", " %") in DOC


def test_the_walls_are_as_the_doc_says():
    assert "Walls are 0.1 m thick and 0.5 m high" in DOC
    walls = generate_layout("maze", 0).walls
    assert {w.thickness for w in walls} == {0.1} and {w.height for w in walls} == {0.5}

"""Generated layouts: the same (family, seed) gives the same file, every layout keeps the
generator's rules, files load back exactly, and the splits stay apart."""

import dataclasses
import itertools
import math

import numpy as np
import pytest

from evofql.world.layouts import (
    FAMILIES,
    SPLITS,
    draw_layout,
    generate_layout,
    layout_name,
    layout_yaml,
    split_of,
    suite_layouts,
)
from evofql.world.layouts.generation import SETTINGS, _start_is_clear, make_layout
from evofql.world.metrics import shortest_path_length
from evofql.world.robot import Pose
from evofql.world.scenario import load_scenario
from evofql.world.scenario_checks import check_reach
from evofql.world.scenario_writer import scenario_yaml

SEEDS = [seeds.start + k for seeds in SPLITS.values() for k in range(4)]
"""Four seeds of each split: twelve layouts of each family."""
CASES = [(family, seed) for family in FAMILIES for seed in SEEDS]


@pytest.fixture(scope="module")
def layouts():
    return {case: generate_layout(*case) for case in CASES}


def test_the_same_seed_writes_the_same_text_and_other_seeds_other_texts():
    for family in FAMILIES:
        first = make_layout(family, 7)
        assert make_layout(family, 7) == first  # made afresh: the same text, bit for bit
        assert layout_yaml(family, 7) == first[1]
        assert make_layout(family, 8)[1] != first[1]
    texts = {layout_yaml(family, 7).split("name:")[1] for family in FAMILIES}
    assert len(texts) == len(FAMILIES)


def test_generate_layout_keeps_what_it_made():
    generate_layout.cache_clear()
    made = generate_layout("rooms", 3)
    assert generate_layout("rooms", 3) is made
    assert generate_layout("rooms", np.int64(3)) == made == make_layout("rooms", 3)[0]


@pytest.mark.parametrize("family", FAMILIES)
def test_the_file_loads_back_to_the_layout(family, tmp_path):
    scenario = generate_layout(family, SPLITS["test"].start)
    for text in (layout_yaml(family, SPLITS["test"].start), scenario_yaml(scenario)):
        path = tmp_path / f"{scenario.name}.yaml"
        path.write_text(text)
        loaded = load_scenario(path)
        assert loaded.source == str(path)
        assert dataclasses.replace(loaded, source=scenario.source) == scenario


@pytest.mark.parametrize("family", FAMILIES)
def test_every_layout_keeps_the_rules(family, layouts):
    rule = SETTINGS.rule
    for seed in SEEDS:
        scenario = layouts[family, seed]
        record = scenario.layout
        assert scenario.name == layout_name(family, seed) == f"{family}-{seed}"
        assert scenario.source == f"generated {family} seed {seed}"
        assert (record.family, record.seed, record.split) == (family, seed, split_of(seed))
        assert scenario.time_limit_s == 120 and scenario.success_rule == "disc"
        assert scenario.target.radius == 0.3
        assert (scenario.jitter.xy_m, scenario.jitter.yaw_deg) == (0.1, 10.0)
        # The record holds what check_reach measures, and the time share keeps the rule.
        report = check_reach(scenario)
        assert record.shortest_path_m == report.shortest_path_m
        assert record.time_share == report.time_share <= rule.max_time_share
        assert record.greedy_share == report.greedy_share
        assert math.isfinite(record.shortest_path_m) and record.shortest_path_m > 2.0
        # Closed: the space reachable from the start stays off the edge of the grid.
        free = report.descent.free
        assert not (free[0].any() or free[-1].any() or free[:, 0].any() or free[:, -1].any())
        # The start is clear, and stays clear under its jitter.
        assert scenario.body_clear_of_walls(scenario.start, margin_m=SETTINGS.start_margin_m)
        rng = np.random.default_rng(seed)
        for _ in range(20):
            scenario.start_pose(rng)
        # Every way to the target is at least ~0.8 m wide: a body that wide gets there.
        assert math.isfinite(shortest_path_length(scenario, clearance_m=0.4))
        xmin, xmax, ymin, ymax = scenario.bounds(margin=0)
        assert min(xmax - xmin, ymax - ymin) > 2.0 and max(xmax - xmin, ymax - ymin) < 11.0


@pytest.mark.parametrize("family", FAMILIES)
def test_walls_have_texture(family, layouts):
    textures = {wall.texture for seed in SEEDS for wall in layouts[family, seed].walls}
    assert textures == {"noise", "checker"}


def test_a_start_whose_jitter_reaches_a_wall_is_refused():
    maze = generate_layout("maze", 0)
    assert _start_is_clear(maze, SETTINGS)
    # Moved towards the nearest wall until only the jitter's rim touches it.
    nearest = min(maze.walls, key=lambda w: math.dist(w.center, (maze.start.x, maze.start.y)))
    for step in np.arange(0.0, 1.0, 0.01):
        moved = dataclasses.replace(maze, start=Pose(
            maze.start.x + step * (nearest.center[0] - maze.start.x),
            maze.start.y + step * (nearest.center[1] - maze.start.y), maze.start.yaw))
        if not _start_is_clear(moved, SETTINGS):
            break
    assert moved.body_clear_of_walls(moved.start, margin_m=SETTINGS.start_margin_m)


def test_mazes_trap_the_straight_way(layouts):
    mazes = [layouts["maze", seed] for seed in SEEDS]
    for maze in mazes:
        report = check_reach(maze)
        descent = report.descent
        start = (round((maze.start.x - descent.origin[0]) / descent.grid_m),
                 round((maze.start.y - descent.origin[1]) / descent.grid_m))
        assert maze.layout.start_trapped and not descent.reaches_goal[start]
    assert sum(maze.layout.greedy_share < 0.5 for maze in mazes) >= len(mazes) // 2


def test_the_splits_are_disjoint_and_named():
    assert list(SPLITS) == ["train", "validation", "test"]
    for a, b in itertools.combinations(SPLITS.values(), 2):
        assert a.step == b.step == 1 and (a.stop <= b.start or b.stop <= a.start)
    for name, seeds in SPLITS.items():
        assert split_of(seeds.start) == split_of(seeds[-1]) == name
    assert split_of(SPLITS["validation"].stop) is None and split_of(-1) is None


def test_the_suite_lies_in_its_split_family_by_family():
    suite = suite_layouts("test")
    assert len(suite) == 25 * len(FAMILIES)
    assert [family for family, _ in suite[::25]] == list(FAMILIES)
    assert all(split_of(seed) == "test" for _, seed in suite)
    assert suite[:3] == [("corridor", 2_000_000), ("corridor", 2_000_001), ("corridor", 2_000_002)]
    assert suite_layouts("validation", per_family=2)[-1] == ("maze", 1_000_001)


def test_a_draw_depends_on_the_generator_alone():
    def drawn(seed):
        rng = np.random.default_rng(seed)
        return [draw_layout(("maze", "rooms"), "validation", rng).name for _ in range(3)]

    first = drawn(5)
    assert drawn(5) == first and drawn(6) != first
    for name in first:
        family, seed = name.rsplit("-", 1)
        assert family in ("maze", "rooms") and split_of(int(seed)) == "validation"


@pytest.mark.parametrize(("call", "message"), [
    (lambda: generate_layout("mazes", 1), r"unknown layout family 'mazes'; did you mean 'maze'"),
    (lambda: generate_layout("maze", 1_500_000), r"layout seed 1500000 is in no split"),
    (lambda: generate_layout("maze", True), r"must be an integer"),
    (lambda: draw_layout((), "train", np.random.default_rng()), r"at least one layout family"),
    (lambda: draw_layout(("maze",), "tset", np.random.default_rng()), r"did you mean 'test'"),
    (lambda: suite_layouts("test", per_family=0), r"per_family must be an integer"),
])
def test_bad_input_is_a_one_line_value_error(call, message):
    with pytest.raises(ValueError, match=message) as error:
        call()
    assert "\n" not in str(error.value)

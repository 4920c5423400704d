"""Scenario files: the built-ins load, user files load, bad files are refused clearly."""

import math

import numpy as np
import pytest
import yaml

from evofql.world.robot import Pose
from evofql.world.scenario import ScenarioError, load_scenario

MINIMAL = {
    "start": {"x": 0.0, "y": 0.0, "yaw_deg": 90},
    "target": {"x": 2.0, "y": 0.0, "radius": 0.25},
    "walls": [{"from": [0, -1], "to": [3, -1]}],
}


def write(tmp_path, data, name="mine.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data) if not isinstance(data, str) else data)
    return path


@pytest.mark.parametrize("name", ["curve", "s-curve", "maze"])
def test_builtin_scenarios_load(name):
    scenario = load_scenario(name)
    assert scenario.name == name
    assert len(scenario.walls) >= 8
    assert scenario.time_limit_s == 120
    # The start is inside the walls' bounding box and not on the target.
    xmin, xmax, ymin, ymax = scenario.bounds(margin=0)
    assert xmin < scenario.start.x < xmax and ymin < scenario.start.y < ymax
    assert scenario.start.distance_to(scenario.target.position) > 3.0


def test_maze_succeeds_within_ten_percent_of_the_initial_distance():
    maze = load_scenario("maze")
    initial = maze.start.distance_to(maze.target.position)
    assert maze.success_rule == "fraction"
    assert maze.is_success(0.099 * initial, initial)
    assert not maze.is_success(0.101 * initial, initial)


def test_user_file_with_every_wall_kind(tmp_path):
    data = dict(MINIMAL, name="mine", wall_defaults={"height": 0.8, "texture": "checker"})
    data["walls"] = [
        {"from": [0, -1], "to": [3, -1], "texture": "flat"},
        {"center": [1, 1], "size": [0.4, 0.2], "yaw_deg": 30},
        {"arc": {"center": [0, 0], "radius": 2, "start_deg": 0, "end_deg": 90, "pieces": 4}},
    ]
    scenario = load_scenario(write(tmp_path, data))
    assert len(scenario.walls) == 1 + 1 + 4
    segment, box, *arc = scenario.walls
    assert segment.texture == "flat" and segment.height == 0.8
    assert segment.length == pytest.approx(3.0 + segment.thickness)
    assert box.yaw == pytest.approx(math.radians(30)) and box.texture == "checker"
    # Arc pieces are chords of the circle: their centres lie inside radius 2.
    assert all(math.hypot(*w.center) < 2 for w in arc)
    assert scenario.start.yaw == pytest.approx(math.pi / 2)
    assert scenario.is_success(0.25, 2.0) and not scenario.is_success(0.26, 2.0)


def test_unknown_key_suggests_the_nearest(tmp_path):
    data = dict(MINIMAL, time_limt_s=60)
    with pytest.raises(ScenarioError, match=r"mine.yaml: time_limt_s: unknown key; did you mean "
                                            r"'time_limit_s'\?"):
        load_scenario(write(tmp_path, data))


def test_unknown_nested_key_names_its_path(tmp_path):
    data = dict(MINIMAL, target={"x": 1, "y": 2, "raduis": 0.3})
    with pytest.raises(ScenarioError, match=r"target.raduis: unknown key; did you mean 'radius'"):
        load_scenario(write(tmp_path, data))


@pytest.mark.parametrize(("change", "message"), [
    ({"time_limit_s": -5}, r"time_limit_s: must be > 0, got -5"),
    ({"start": {"x": "zero", "y": 0}}, r"start.x: expected a number, got 'zero'"),
    ({"walls": []}, r"walls: expected a non-empty list"),
    ({"walls": [{"from": [0, 0], "to": [0, 0]}]}, r"walls\[0\]: a wall segment needs two"),
    ({"walls": [{"from": [0, 0]}]}, r"walls\[0\].to: missing required key"),
    ({"walls": [{"from": [0, 0], "to": [1, 0], "texture": "nosie"}]},
     r"walls\[0\].texture: unknown texture 'nosie'; did you mean 'noise'"),
    ({"walls": [{"center": [0, 0], "size": [1, 0]}]}, r"walls\[0\].size: both sides must be > 0"),
    ({"success": {"rule": "box"}}, r"success.rule: expected one of disc, fraction"),
    ({"success": {"rule": "fraction", "fraction": 1.5}}, r"success.fraction: must be < 1"),
    ({"target": {"x": 1}}, r"target.y: missing required key"),
])
def test_bad_values_name_file_key_and_reason(tmp_path, change, message):
    path = write(tmp_path, dict(MINIMAL, **change))
    with pytest.raises(ScenarioError, match=message) as error:
        load_scenario(path)
    assert str(error.value).startswith(str(path))


def test_missing_top_level_key(tmp_path):
    data = {k: v for k, v in MINIMAL.items() if k != "walls"}
    with pytest.raises(ScenarioError, match="walls: missing required key"):
        load_scenario(write(tmp_path, data))


def test_not_yaml_and_not_a_file(tmp_path):
    with pytest.raises(ScenarioError, match="not valid YAML"):
        load_scenario(write(tmp_path, "start: [unclosed"))
    with pytest.raises(ScenarioError, match="Did you mean 's-curve'"):
        load_scenario("s_curve")


JITTERED = dict(MINIMAL, start={"x": 0.0, "y": 0.0, "yaw_deg": 90,
                                "jitter": {"xy_m": 0.2, "yaw_deg": 10}})


def test_start_pose_without_rng_or_jitter_is_the_nominal_start(tmp_path):
    jittered = load_scenario(write(tmp_path, JITTERED))
    assert jittered.jitter.xy_m == 0.2 and jittered.jitter.yaw_deg == 10
    assert jittered.start_pose() == jittered.start
    still = load_scenario(write(tmp_path, MINIMAL, "still.yaml"))
    assert still.jitter.xy_m == 0 and still.jitter.yaw_deg == 0
    assert still.start_pose(np.random.default_rng(0)) == still.start


def test_jittered_starts_are_uniform_over_the_disc_and_the_yaw_interval(tmp_path):
    jittered = load_scenario(write(tmp_path, JITTERED))
    poses = [jittered.start_pose(np.random.default_rng(seed)) for seed in range(2000)]
    radii = np.array([math.hypot(p.x, p.y) for p in poses])
    yaw_offsets = np.degrees([p.yaw for p in poses]) - 90
    assert radii.max() <= 0.2 and yaw_offsets.min() >= -10 and yaw_offsets.max() <= 10
    # Uniform in area: half the draws fall inside radius 0.2 / √2 (not inside 0.1, as a
    # radius uniform in [0, 0.2] would give); the yaw offset has mean 0 and variance 10²/3.
    assert np.mean(radii <= 0.2 / math.sqrt(2)) == pytest.approx(0.5, abs=0.04)
    assert np.mean(yaw_offsets) == pytest.approx(0, abs=0.5)
    assert np.var(yaw_offsets) == pytest.approx(100 / 3, rel=0.1)


def test_jittered_start_is_the_same_for_the_same_seed(tmp_path):
    jittered = load_scenario(write(tmp_path, JITTERED))
    draws = [jittered.start_pose(np.random.default_rng(7)) for _ in range(2)]
    assert draws[0] == draws[1] != jittered.start


def test_jittered_start_is_never_inside_a_wall(tmp_path):
    # A wall 0.3 m to the left of the start: the body (half width 0.19 m) overlaps it from
    # part of the 0.3 m disc, so some draws must be redrawn.
    data = dict(MINIMAL, start={"x": 0, "y": 0, "yaw_deg": 0,
                                "jitter": {"xy_m": 0.3, "yaw_deg": 20}},
                walls=[{"from": [-2, 0.45], "to": [2, 0.45]}])
    near_wall = load_scenario(write(tmp_path, data))
    rng = np.random.default_rng(0)
    raw = [Pose(r * math.cos(t), r * math.sin(t), 0.0)
           for r, t in zip(0.3 * np.sqrt(rng.random(500)), rng.uniform(0, 2 * math.pi, 500),
                           strict=True)]
    assert not all(near_wall.body_clear_of_walls(p) for p in raw)
    poses = [near_wall.start_pose(np.random.default_rng(seed)) for seed in range(300)]
    assert all(near_wall.body_clear_of_walls(p) for p in poses)
    assert max(p.y for p in poses) < 0.4 - 0.19


def test_a_start_with_no_room_fails_clearly(tmp_path):
    data = dict(MINIMAL, start={"x": 0, "y": -1, "yaw_deg": 0, "jitter": {"xy_m": 0.05}})
    boxed = load_scenario(write(tmp_path, data))
    with pytest.raises(ScenarioError, match=r"mine.yaml: start.jitter: no start pose clear of "
                                            r"the walls in 100 draws"):
        boxed.start_pose(np.random.default_rng(0))


@pytest.mark.parametrize(("jitter", "message"), [
    ({"xy_m": -0.1}, r"start.jitter.xy_m: must be >= 0, got -0.1"),
    ({"yaw_deg": 200}, r"start.jitter.yaw_deg: must be <= 180, got 200"),
    ({"xy": 0.1}, r"start.jitter.xy: unknown key; did you mean 'xy_m'"),
    ({"yaw_deg": "ten"}, r"start.jitter.yaw_deg: expected a number, got 'ten'"),
    ([0.1, 10], r"start.jitter: expected a mapping, got list"),
])
def test_bad_jitter_names_the_key(tmp_path, jitter, message):
    data = dict(MINIMAL, start={"x": 0, "y": 0, "jitter": jitter})
    with pytest.raises(ScenarioError, match=message):
        load_scenario(write(tmp_path, data))

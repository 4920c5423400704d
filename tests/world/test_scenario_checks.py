"""The reach rule: shortest path against the time limit, and the greedy-descent share."""

import math
import re
from importlib import resources
from pathlib import Path

import numpy as np
import pytest
import yaml

from evofql.cli import main
from evofql.world.metrics import shortest_path_length
from evofql.world.robot import Pose
from evofql.world.scenario import ScenarioError, load_scenario, parse_scenario
from evofql.world.scenario_checks import (
    A1_SPEED_M_S,
    ReachRule,
    ScenarioReachWarning,
    check_reach,
    greedy_descent_ends,
    greedy_descent_share,
    straight_run_m,
    warn_if_out_of_reach,
)


def scenario(data, name="test"):
    return parse_scenario(data, name, name)


def box_room(xmin, xmax, ymin, ymax):
    """Four walls around a room (centre lines on the given coordinates)."""
    return [{"from": [xmin, ymin], "to": [xmax, ymin]}, {"from": [xmax, ymin], "to": [xmax, ymax]},
            {"from": [xmax, ymax], "to": [xmin, ymax]}, {"from": [xmin, ymax], "to": [xmin, ymin]}]


def test_a1_speed_is_wheel_speed_times_wheel_radius():
    assert pytest.approx(0.195) == A1_SPEED_M_S  # 2.0 rad/s x 0.0975 m


def test_greedy_descent_by_hand_on_a_tiny_grid():
    # Target at cell (4, 2); a wall blocks cells (3, 1..3) in front of it.
    i, j = np.mgrid[0:5, 0:5]
    distance = np.hypot(i - 4, j - 2)
    free = np.ones((5, 5), dtype=bool)
    free[3, 1:4] = False
    goal = distance == 0
    ends = greedy_descent_ends(distance, free, goal).reshape(-1)

    def end(cell):
        return divmod(int(ends[cell[0] * 5 + cell[1]]), 5)

    # (2, 2): all three neighbours nearer the target are blocked; (2, 1) and (2, 3) are
    # at √5 > 2: a local minimum at the wall.
    assert end((2, 2)) == (2, 2)
    assert end((0, 2)) == (2, 2)
    # (0, 0) at √20 steps to (1, 1) at √10 (not (1, 0) at √13), then to (2, 2) at 2.
    assert end((0, 0)) == (2, 2)
    # (3, 0) at √5, beside the wall, steps to (4, 1) at 1, then into the goal.
    assert end((3, 0)) == (4, 2)
    assert end((3, 4)) == (4, 2)
    # A cell in the goal stays there; a blocked cell points to itself.
    assert end((4, 2)) == (4, 2) and end((3, 2)) == (3, 2)


def test_open_floor_descends_to_the_goal_from_everywhere():
    room = scenario({"start": {"x": 0, "y": 0}, "target": {"x": 3, "y": 0},
                     "walls": box_room(-1, 4, -2, 2)})
    assert greedy_descent_share(room) == 1.0


def test_a_wall_facing_the_target_traps_the_half_behind_it():
    # A room 4 m x 4 m split at y = 1 by a wall open on the right (x from 1 to 2).
    # The target (0, 2) is above the wall's middle: from below, the descent meets the wall
    # and slides to the foot of the target, x = 0, and sticks there. Free space (robot centre
    # 0.24 m from wall centre lines): 3.52 m x 1.52 m below, the same above, and the gap
    # 0.52 m x 0.48 m, which leads up: (5.35 + 0.25) / (2 x 5.35 + 0.25) = 0.51.
    walls = [*box_room(-2, 2, -1, 3), {"from": [-2, 1], "to": [1, 1]}]
    room = scenario({"start": {"x": 0, "y": 2.5}, "target": {"x": 0, "y": 2},
                     "walls": walls})
    assert greedy_descent_share(room) == pytest.approx(0.51, abs=0.03)
    # With the target above the gap instead, the descent slides along the wall and round
    # its end: everything leads to the goal.
    open_room = scenario({"start": {"x": 0, "y": 2.5}, "target": {"x": 1.5, "y": 2},
                          "walls": walls})
    assert greedy_descent_share(open_room) > 0.97


def test_free_space_is_only_what_the_start_can_reach():
    # A closed room beside the one with the start: its area does not count.
    walls = [*box_room(-1, 4, -2, 2), *box_room(6, 20, -2, 2)]
    room = scenario({"start": {"x": 0, "y": 0}, "target": {"x": 3, "y": 0}, "walls": walls})
    assert greedy_descent_share(room) == 1.0


def test_time_share_by_hand_and_a_file_that_breaks_it_warns():
    # 5 m to the target, less its 0.3 m radius: 4.7 m = 24.1 s at 0.195 m/s.
    data = {"start": {"x": 0, "y": 0}, "target": {"x": 5, "y": 0, "radius": 0.3},
            "walls": box_room(-1, 6, -2, 2), "time_limit_s": 30}
    report = check_reach(scenario(data, "short.yaml"))
    assert report.shortest_path_m == pytest.approx(4.7, abs=0.06)
    assert report.drive_time_s == pytest.approx(24.1, abs=0.4)
    assert report.time_share == pytest.approx(0.80, abs=0.015)
    with pytest.warns(ScenarioReachWarning, match=r"short.yaml: the shortest path \(4.7 m\) "
                                                  r"takes 24 s .* 8[01]% of the 30 s limit"):
        warn_if_out_of_reach(scenario(data, "short.yaml"))
    relaxed = check_reach(scenario(dict(data, time_limit_s=120)))
    assert relaxed.problems() == []
    # The rule's numbers are settings: a stricter rule breaks where the default does not.
    assert check_reach(scenario(dict(data, time_limit_s=120)),
                       ReachRule(max_time_share=0.1)).problems()


def test_a_trap_that_breaks_the_greedy_rule_warns():
    # The target behind a cup facing it from the start's side: most descents end in the cup.
    walls = [*box_room(-3, 3, -3, 3), {"from": [-2, 1], "to": [2, 1]},
             {"from": [-2, 1], "to": [-2, 0]}, {"from": [2, 1], "to": [2, 0]}]
    trap = scenario({"start": {"x": 0, "y": -2}, "target": {"x": 0, "y": 2}, "walls": walls},
                    "trap.yaml")
    report = check_reach(trap)
    assert report.greedy_share < 0.5
    with pytest.warns(ScenarioReachWarning, match="trap.yaml: a greedy descent .* leads into"):
        warn_if_out_of_reach(trap)


@pytest.mark.parametrize("name", ["curve", "s-curve", "maze"])
def test_shipped_scenarios_keep_the_rule(name):
    assert check_reach(load_scenario(name)).problems() == []


HELDOUT = Path(__file__).resolve().parents[2] / "heldout"


@pytest.mark.parametrize("name", ["zigzag", "pillars"])
def test_held_out_scenarios_keep_the_rule(name):
    assert check_reach(load_scenario(HELDOUT / f"{name}.yaml")).problems() == []


def test_the_maze_is_the_hardest_and_its_file_states_its_figures():
    reports = {name: check_reach(load_scenario(name)) for name in ("curve", "s-curve", "maze")}
    maze = reports["maze"]
    assert maze.shortest_path_m > max(r.shortest_path_m for r in reports.values() if r is not maze)
    assert maze.greedy_share < min(r.greedy_share for r in reports.values() if r is not maze)
    text = resources.files("evofql.world.scenarios").joinpath("maze.yaml").read_text()
    stated = re.search(r"shortest path ([\d.]+) m = (\d+) s .* = (\d+) % .*\n.* from (\d+) %",
                       text)
    assert stated, "maze.yaml no longer states its figures"
    length, seconds, share, greedy = (float(g) for g in stated.groups())
    assert length == pytest.approx(maze.shortest_path_m, abs=0.005)
    assert seconds == round(maze.drive_time_s)
    assert share == round(100 * maze.time_share)
    assert greedy == round(100 * maze.greedy_share)


def test_body_footprint_against_a_wall_by_hand():
    # Wall box x in [0.95, 1.05]. The body's front is 0.1825 m ahead of the axle
    # (0.455 / 2 - 0.045); its half width is 0.1905 m.
    room = scenario({"start": {"x": 0, "y": 0}, "target": {"x": -2, "y": 0},
                     "walls": [{"from": [1, -1], "to": [1, 1]}]})
    assert room.body_clear_of_walls(Pose(0.76, 0, 0))          # front at 0.9425
    assert not room.body_clear_of_walls(Pose(0.78, 0, 0))      # front at 0.9625
    assert room.body_clear_of_walls(Pose(0.75, 0, math.pi / 2))      # side at 0.9405
    assert not room.body_clear_of_walls(Pose(0.77, 0, math.pi / 2))  # side at 0.9605
    assert not room.body_clear_of_walls(Pose(0.70, 0, 0), margin_m=0.1)


def test_straight_run_ends_head_on_or_clips_a_wall_end():
    head_on = scenario({"start": {"x": 0, "y": 0}, "target": {"x": -2, "y": 0},
                        "walls": [{"from": [2, -1], "to": [2, 1]}]})
    # Face at 1.95, front 0.1825 m ahead of the axle: 1.7675 m, to the 0.02 m step.
    assert straight_run_m(head_on) == pytest.approx(1.76, abs=0.011)
    assert straight_run_m(head_on, margin_m=-0.1) - straight_run_m(head_on) == pytest.approx(
        0.1, abs=0.03)
    # A stub whose end (y = -0.10) overlaps the body's side (y >= -0.19) by 9 cm.
    clip = scenario({"start": {"x": 0, "y": 0}, "target": {"x": -2, "y": 0},
                     "walls": [{"from": [2, -1], "to": [2, -0.15]}]})
    assert straight_run_m(clip) == pytest.approx(1.76, abs=0.011)
    assert straight_run_m(clip, margin_m=-0.1) == 20.0


@pytest.mark.parametrize("name", ["curve", "s-curve", "maze"])
def test_driving_straight_from_a_shipped_start_meets_a_wall_head_on(name):
    shipped = load_scenario(name)
    run = straight_run_m(shipped)
    assert run > 2.0
    assert straight_run_m(shipped, margin_m=-0.1) - run < 0.3


def test_a_scenario_too_large_for_the_grid_fails_clearly():
    huge = scenario({"start": {"x": 0, "y": 0}, "target": {"x": 3, "y": 0},
                     "walls": [{"from": [0, 5], "to": [90000, 5]}]}, "huge.yaml")
    with pytest.raises(ScenarioError, match=r"huge.yaml: spans .* too large for an occupancy"):
        shortest_path_length(huge)


def test_view_prints_both_figures_and_warns_on_a_broken_rule(tmp_path, capsys):
    data = {"name": "short", "start": {"x": 0, "y": 0},
            "target": {"x": 5, "y": 0, "radius": 0.3}, "walls": box_room(-1, 6, -2, 2),
            "time_limit_s": 30}
    path = tmp_path / "short.yaml"
    path.write_text(yaml.safe_dump(data))
    assert main(["view", str(path), "--out", str(tmp_path / "out")]) == 0
    captured = capsys.readouterr()
    assert "shortest path: 4.7" in captured.out and "from 100% of the free space" in captured.out
    assert re.search(r"warning: .*short.yaml: the shortest path .* 8[01]% of the 30 s limit",
                     captured.err)
    assert (tmp_path / "out" / "short-map.png").is_file()

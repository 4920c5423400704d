"""SPL and the shortest path it is measured against."""

import math

import pytest

from evofql.metrics import shortest_path_length, success_weighted_by_path_length
from evofql.scenario import load_scenario, parse_scenario


def test_open_floor_shortest_path_is_the_straight_line_to_the_disc():
    scenario = parse_scenario({"start": {"x": 0, "y": 0}, "target": {"x": 3, "y": 0,
                                                                     "radius": 0.3},
                               "walls": [{"from": [-2, 5], "to": [5, 5]}]}, "open", "open")
    # 3 m to the centre, less the 0.3 m radius; within one grid cell.
    assert shortest_path_length(scenario) == pytest.approx(2.7, abs=0.06)


def test_a_wall_in_the_way_lengthens_the_path():
    scenario = parse_scenario({"start": {"x": 0, "y": 0}, "target": {"x": 3, "y": 0},
                               "walls": [{"from": [1.5, -1], "to": [1.5, 1]}]}, "w", "w")
    straight = 3.0 - 0.3
    length = shortest_path_length(scenario)
    # Around the wall's end (1.05 m from the axis, plus clearance): longer than straight.
    assert length > straight + 0.5
    assert math.isfinite(length)


def test_the_curve_is_longer_than_its_chord():
    curve = load_scenario("curve")
    chord = curve.start.distance_to(curve.target.position) - curve.target.radius
    assert chord < shortest_path_length(curve) < 7.2  # the centre line is 6.84 m to the disc


def test_spl_by_hand():
    # Successes of path 10 m and 5 m (shortest 5 m) and one failure: (0.5 + 1 + 0) / 3.
    assert success_weighted_by_path_length([True, True, False], [10.0, 5.0, 1.0], 5.0) == (
        pytest.approx(0.5))
    assert success_weighted_by_path_length([], [], 5.0) == 0.0
    assert success_weighted_by_path_length([True], [4.0], math.inf) == 0.0

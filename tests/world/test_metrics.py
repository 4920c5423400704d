"""SPL and the shortest path it is measured against."""

import heapq
import itertools
import math

import numpy as np
import pytest

from evofql.world.metrics import (
    CLEARANCE_M,
    GRID_M,
    occupancy,
    shortest_path_length,
    success_weighted_by_path_length,
)
from evofql.world.scenario import load_scenario, parse_scenario

NEIGHBOURS = [(di, dj) for di, dj in itertools.product((-1, 0, 1), repeat=2) if di or dj]


def eight_connected_length(scenario):
    """The ℓ that Lazy Theta* replaced: Dijkstra over the 8-connected grid of
    :func:`occupancy`, from the start's cell to the nearest cell centre in the goal disc."""
    blocked, (x0, y0) = occupancy(scenario, clearance_m=CLEARANCE_M, grid_m=GRID_M)
    start = (round((scenario.start.x - x0) / GRID_M), round((scenario.start.y - y0) / GRID_M))
    blocked[start] = False
    best = np.full(blocked.shape, np.inf)
    best[start] = 0.0
    queue = [(0.0, start)]
    while queue:
        length, (i, j) = heapq.heappop(queue)
        if length > best[i, j]:
            continue
        if math.hypot(x0 + i * GRID_M - scenario.target.x,
                      y0 + j * GRID_M - scenario.target.y) <= scenario.goal_radius_m():
            return length
        for di, dj in NEIGHBOURS:
            a, b = i + di, j + dj
            step = GRID_M * math.hypot(di, dj)
            if (0 <= a < blocked.shape[0] and 0 <= b < blocked.shape[1] and not blocked[a, b]
                    and length + step < best[a, b]):
                best[a, b] = length + step
                heapq.heappush(queue, (length + step, (a, b)))
    return math.inf


def open_floor(angle_deg, distance=4.0):
    """The target ``distance`` m from the start at ``angle_deg``; one wall, out of the way."""
    angle = math.radians(angle_deg)
    return parse_scenario({"start": {"x": 0, "y": 0},
                           "target": {"x": distance * math.cos(angle),
                                      "y": distance * math.sin(angle), "radius": 0.3},
                           "walls": [{"from": [-1, -1], "to": [-1, -0.5]}]}, "open", "open")


@pytest.mark.parametrize("angle_deg", [0.0, 22.5, 45.0])
def test_open_floor_shortest_path_is_the_straight_line_to_the_disc(angle_deg):
    # 4 m to the centre, less the 0.3 m radius; within one grid cell at any angle.
    assert shortest_path_length(open_floor(angle_deg)) == pytest.approx(3.7, abs=GRID_M)


def test_an_eight_connected_path_is_8_percent_too_long_at_22_5_degrees():
    # 4 cos 22.5° straight steps and diagonals: (cos 22.5° + (√2 - 1) sin 22.5°) = 1.082.
    assert eight_connected_length(open_floor(22.5)) == pytest.approx(4 * 1.0824 - 0.3,
                                                                      abs=GRID_M)


def test_the_path_round_the_end_of_a_wall_is_the_tangents_and_the_arcs():
    # The wall is the box x in [1.45, 1.55], y in [-1.05, 1.05] (its 0.1 m thickness adds
    # 0.05 m at each end); inflated by c = 0.1905 m, its top end is two quarter circles of
    # radius c round (1.45, 1.05) and (1.55, 1.05) joined by a flat 0.1 m. The shortest path
    # from (0, 0) to the disc of 0.3 m round (3, 0) is symmetric about x = 1.5: a tangent
    # from the start to the first circle, its arc, the flat, the second arc, and the tangent
    # towards the target, less the disc's radius.
    scenario = parse_scenario({"start": {"x": 0, "y": 0}, "target": {"x": 3, "y": 0},
                               "walls": [{"from": [1.5, -1], "to": [1.5, 1]}]}, "w", "w")
    c = CLEARANCE_M
    to_corner = math.hypot(1.45, 1.05)
    tangent = math.sqrt(to_corner ** 2 - c ** 2)
    # The tangent's heading: the corner's bearing turned away from it by asin(c / distance);
    # the path turns through twice that heading over the two arcs.
    heading = math.atan2(1.05, 1.45) + math.asin(c / to_corner)
    analytic = 2 * tangent + 2 * heading * c + 0.1 - 0.3
    assert analytic == pytest.approx(3.640, abs=0.001)
    # Vertices at cell centres stand up to a cell off the corner: within a cell, never short.
    length = shortest_path_length(scenario)
    assert analytic - 0.005 < length < analytic + GRID_M
    assert length < eight_connected_length(scenario)


def test_no_way_to_the_goal_is_an_infinite_length():
    # The start shut in a room of 2 m x 2 m, the target outside it.
    room = [{"from": [-1, -1], "to": [1, -1]}, {"from": [1, -1], "to": [1, 1]},
            {"from": [1, 1], "to": [-1, 1]}, {"from": [-1, 1], "to": [-1, -1]}]
    scenario = parse_scenario({"start": {"x": 0, "y": 0}, "target": {"x": 3, "y": 0},
                               "walls": room}, "shut", "shut")
    assert shortest_path_length(scenario) == math.inf


@pytest.mark.parametrize("name", ["curve", "s-curve", "maze"])
def test_the_shortest_path_is_never_longer_than_the_eight_connected_one(name):
    scenario = load_scenario(name)
    grid_path = eight_connected_length(scenario)
    # Shorter by the grid's detour on the straight runs (here 6 to 7 %), never longer.
    assert 0.9 * grid_path < shortest_path_length(scenario) < grid_path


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

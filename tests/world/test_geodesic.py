"""Lazy Theta* on small grids, by hand (units: cells)."""

import math

import numpy as np
import pytest

from evofql.world.geodesic import segment_is_clear, theta_star_length


def test_a_segment_is_blocked_by_a_cell_it_passes_through_only():
    blocked = np.zeros((5, 5), dtype=bool)
    assert segment_is_clear(blocked, 0.0, 0.0, 4.0, 2.0)
    blocked[2, 1] = True  # the line y = x / 2 runs through this cell's centre
    assert not segment_is_clear(blocked, 0.0, 0.0, 4.0, 2.0)
    assert segment_is_clear(blocked, 0.0, 0.0, 4.0, 0.0)
    assert not segment_is_clear(blocked, 0.0, 0.0, 5.0, 0.0)  # leaves the grid


def test_a_diagonal_step_passes_between_two_blocked_cells_as_on_the_8_connected_grid():
    blocked = np.zeros((3, 3), dtype=bool)
    blocked[1, 0] = blocked[0, 1] = True
    assert segment_is_clear(blocked, 0.0, 0.0, 1.0, 1.0)
    assert segment_is_clear(blocked, 0.0, 0.0, 2.0, 2.0)
    assert not segment_is_clear(blocked, 0.0, 0.0, 2.0, 1.0)


def test_open_grid_path_is_straight_to_the_rim():
    blocked = np.zeros((12, 12), dtype=bool)
    assert theta_star_length(blocked, 0, 0, 10.0, 5.0, 0.0) == pytest.approx(math.sqrt(125))
    assert theta_star_length(blocked, 0, 0, 10.0, 5.0, 2.0) == pytest.approx(
        math.sqrt(125) - 2)


def test_a_wall_makes_the_path_bend_at_its_end():
    # A wall across x = 5 for y <= 3 on a 11 x 11 grid; from (0, 0) to (10, 0) the path
    # bends at (5, 4), the free cell above the wall's end: 2 sqrt(25 + 16). (The segment
    # from (0, 0) to (5, 4) enters column 5 at y = 3.6, above the wall's cell (5, 3).)
    blocked = np.zeros((11, 11), dtype=bool)
    blocked[5, :4] = True
    assert theta_star_length(blocked, 0, 0, 10.0, 0.0, 0.0) == pytest.approx(
        2 * math.sqrt(41))
    blocked[5, :] = True
    assert theta_star_length(blocked, 0, 0, 10.0, 0.0, 0.0) == math.inf

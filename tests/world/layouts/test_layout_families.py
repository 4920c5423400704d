"""Each family draws what its settings say: corridors with turns both ways, square and
rounded, and dead ends; rooms whose doors stand off the straight way; pillars with room to
pass on every side; mazes with loops and dead ends. And the shared geometry is right."""

import itertools
import math
import re

import numpy as np
import pytest

from evofql.world.layouts import SPLITS, generate_layout
from evofql.world.layouts.corridor import CorridorSettings, draw_corridor
from evofql.world.layouts.geometry import Frame, WallList, footprint, gap
from evofql.world.layouts.maze import Grid, draw_grid
from evofql.world.layouts.pillars import PillarsSettings
from evofql.world.layouts.rooms import RoomsSettings

SEEDS = [seeds.start + k for seeds in SPLITS.values() for k in range(4)]


def blocks(wall, a, b, step=0.02) -> bool:
    """Whether the segment from a to b passes through the wall's footprint."""
    c, s = math.cos(wall.yaw), math.sin(wall.yaw)
    for t in np.linspace(0.0, 1.0, int(math.dist(a, b) / step) + 2):
        dx = a[0] + t * (b[0] - a[0]) - wall.center[0]
        dy = a[1] + t * (b[1] - a[1]) - wall.center[1]
        if abs(c * dx + s * dy) <= wall.length / 2 and abs(-s * dx + c * dy) <= wall.thickness / 2:
            return True
    return False


def test_corridors_turn_both_ways_square_and_rounded_with_dead_ends():
    settings = CorridorSettings()
    found = {"turns": set(), "left": 0, "right": 0, "rounded": 0, "square": 0, "stubs": 0,
             "branches": 0}
    for seed in range(200):
        plan = draw_corridor(np.random.default_rng(seed))
        if plan is None:
            continue
        width, turns, lefts, rights, rounded, stubs, branches = re.fullmatch(
            r"A corridor ([\d.]+) m wide with (\d) turns \((\d) left, (\d) right; (\d) "
            r"rounded\), (\d) dead ends? straight ahead at a turn and (\d) side branch(?:es)?\.",
            plan.description).groups()
        assert settings.width_m[0] <= float(width) <= settings.width_m[1]
        assert int(lefts) + int(rights) == int(turns)
        assert sum("arc" in wall for wall in plan.walls) == int(rounded)
        found["turns"].add(int(turns))
        for key, value in (("left", lefts), ("right", rights), ("rounded", rounded),
                           ("stubs", stubs), ("branches", branches)):
            found[key] += int(value)
        found["square"] += int(turns) - int(rounded)
    assert found.pop("turns") == set(range(settings.turns[0], settings.turns[1] + 1))
    assert all(count > 20 for count in found.values()), found


def test_a_corridor_that_would_cross_itself_is_refused():
    assert any(draw_corridor(np.random.default_rng(seed)) is None for seed in range(50))


def test_rooms_doors_stand_off_the_straight_way():
    settings = RoomsSettings()
    counts = set()
    for seed in SEEDS:
        rooms = generate_layout("rooms", seed)
        counts.add(int(rooms.description.split()[0]))
        a, b = (rooms.start.x, rooms.start.y), rooms.target.position
        assert math.dist(a, b) >= settings.min_distance_m
        assert any(blocks(wall, a, b) for wall in rooms.walls)
    assert counts == set(range(settings.rooms[0], settings.rooms[1] + 1))


def test_pillars_leave_room_to_pass_on_every_side():
    settings = PillarsSettings()
    for seed in SEEDS:
        hall = generate_layout("pillars", seed)
        boundary, obstacles = hall.walls[:4], hall.walls[4:]
        assert len(obstacles) >= 3
        shapes = [np.asarray(w.corners()) for w in obstacles]
        for a, b in itertools.combinations(shapes, 2):
            assert gap(a, b) >= settings.gap_m - 1e-3
        for shape in shapes:
            assert min(gap(shape, np.asarray(w.corners())) for w in boundary) \
                >= settings.gap_m - 1e-3
            for point in ((hall.start.x, hall.start.y), hall.target.position):
                dot = footprint(point, (1e-6, 1e-6), 0.0)
                assert gap(shape, dot) >= settings.keep_clear_m - 1e-3


def test_a_spanning_tree_joins_every_cell_and_opening_walls_adds_loops():
    rng = np.random.default_rng(3)
    tree = draw_grid(rng, 6, 5, open_share=0.0)
    passages = tree.east.size + tree.north.size - tree.east.sum() - tree.north.sum()
    assert passages == 6 * 5 - 1 and (tree.steps_from((0, 0)) >= 0).all()
    assert tree.dead_ends() >= 2
    opened = draw_grid(np.random.default_rng(3), 6, 5, open_share=0.5)
    assert opened.east.sum() + opened.north.sum() < tree.east.sum() + tree.north.sum()
    assert (opened.steps_from((0, 0)) <= tree.steps_from((0, 0))).all()


def test_a_greedy_walk_sticks_in_a_u():
    """Three cells in a row, the middle one's top closed: from the bottom middle towards the
    top middle the walk stops at once; towards the bottom right it arrives."""
    east = np.zeros((2, 2), dtype=bool)
    north = np.array([[False], [True], [False]])
    grid = Grid(east=east, north=north)
    assert grid.greedy_walk_sticks((1, 0), (1, 1))
    assert not grid.greedy_walk_sticks((1, 0), (2, 0))
    assert grid.steps_from((1, 0))[1, 1] == 3


def test_the_eight_frames_move_points_and_directions_alike():
    size = (4.0, 3.0)
    frames = {}
    for seed in range(100):
        frame = Frame.drawn(np.random.default_rng(seed), size)
        frames[frame.quarter_turns, frame.mirror] = frame
    assert len(frames) == 8
    for frame in frames.values():
        corners = [frame.point(p) for p in ((0, 0), (size[0], 0), (0, size[1]), size)]
        assert min(x for x, _ in corners) == 0 and min(y for _, y in corners) == 0
        assert sorted({x for x, _ in corners} | {y for _, y in corners}) == [0, 3.0, 4.0]
        for degrees in (0.0, 30.0, 90.0, 200.0):
            a = frame.point((1.0, 1.0))
            b = frame.point((1.0 + math.cos(math.radians(degrees)),
                             1.0 + math.sin(math.radians(degrees))))
            moved = math.degrees(math.atan2(b[1] - a[1], b[0] - a[0])) % 360
            assert moved == pytest.approx(frame.angle(degrees), abs=0.1)


def test_an_arc_keeps_its_quarter_sweep_through_a_frame():
    walls = WallList(np.random.default_rng(0), Frame(1, True))
    walls.arc((0.0, 0.0), 1.0, 270.0, 360.0, 6)
    arc = walls.entries[0]["arc"]
    assert abs(arc["end_deg"] - arc["start_deg"]) == 90


def test_gaps_between_footprints():
    a = footprint((0.0, 0.0), (1.0, 1.0), 0.0)
    assert gap(a, footprint((2.0, 0.0), (1.0, 1.0), 0.0)) == pytest.approx(1.0)
    assert gap(a, footprint((2.0, 2.0), (1.0, 1.0), 0.0)) == pytest.approx(math.sqrt(2))
    assert gap(a, footprint((0.9, 0.0), (1.0, 1.0), 45.0)) == 0.0
    assert gap(a, footprint((0.0, 1.5), (1.0, 0.2), 90.0)) == pytest.approx(0.5)

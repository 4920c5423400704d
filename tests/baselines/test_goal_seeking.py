"""The goal-seeking baselines, Bug2 and the potential field: their decisions on hand-made
sonar ranges and poses, and whole episodes on the small layouts of ``tests/scenarios/``
(``u-trap``, ``turning-corridor``, ``room-door``), from their nominal starts."""

import math
from pathlib import Path

import numpy as np
import pytest

from evofql.baselines.bug2 import FOLLOW, TO_GOAL, Bug2Policy, mline_offset_m
from evofql.baselines.goal_seeking import (
    ESCAPE,
    FORWARD,
    LEFT,
    RIGHT,
    goal_position,
    sonar_points,
    sonars_towards,
    steer_action,
)
from evofql.baselines.potential_field import (
    PotentialFieldPolicy,
    PotentialFieldSettings,
    field_force,
)
from evofql.baselines.wall_following import WallFollower, orbit_turn_rad
from evofql.environment.navigation_env import NavigationEnv
from evofql.environment.rollout import Callback, rollout
from evofql.world import robot
from evofql.world.robot import Pose

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"


def _sonar(**ranges):
    sonar = np.full(robot.NUM_SONARS, robot.NO_DETECTION)
    for index, distance in ranges.items():
        sonar[int(index[1:])] = distance
    return sonar


def _info(x=0.0, y=0.0, yaw=0.0, goal=(3.0, 0.0)):
    """An env info at pose (x, y, yaw) with the target at ``goal``."""
    bearing = math.atan2(goal[1] - y, goal[0] - x) - yaw
    return {"x": x, "y": y, "yaw": yaw, "target_distance": math.hypot(goal[0] - x, goal[1] - y),
            "target_bearing": (bearing + math.pi) % (2 * math.pi) - math.pi}


def _obs(sonar):
    return {"sonar": sonar}


WALL_AHEAD = _sonar(s2=0.35, s3=0.30, s4=0.30, s5=0.35)


# --- shared pieces -------------------------------------------------------------------------

def test_the_goal_is_placed_from_the_pose_distance_and_bearing():
    info = {"x": 1.0, "y": 2.0, "yaw": math.pi / 2, "target_distance": 2.0,
            "target_bearing": -math.pi / 2}
    assert goal_position(info) == pytest.approx((3.0, 2.0))


def test_sonar_echoes_become_points_of_the_robot_frame():
    points = sonar_points(_sonar(s0=0.5, s3=0.2))
    assert points[0] == pytest.approx((0.069, 0.136 + 0.5))
    assert points[3] == pytest.approx((0.166 + 0.2 * math.cos(math.radians(10)),
                                       0.027 + 0.2 * math.sin(math.radians(10))))
    assert np.isnan(points[1]).all() and np.isnan(points[4:]).all()


def test_the_sonars_towards_a_bearing_and_the_steering_dead_band():
    assert set(sonars_towards(0.0, math.radians(15))) == {3, 4}
    assert set(sonars_towards(-math.pi / 2, math.radians(45))) == {6, 7, 8, 9}
    assert steer_action(0.05, 0.1) == FORWARD
    assert steer_action(0.2, 0.1) == LEFT and steer_action(-0.2, 0.1) == RIGHT


# --- potential field -----------------------------------------------------------------------

def test_the_repulsion_is_khatibs_gradient_within_the_influence_distance():
    settings = PotentialFieldSettings()
    eta, rho0 = settings.repulsion_gain_m3, settings.influence_m
    # One echo on sonar 3 (+10°) with the goal in the same direction: it pushes straight back.
    force = field_force(_sonar(s3=0.5), math.radians(10), settings)
    push = eta * (1 / 0.5 - 1 / rho0) / 0.5 ** 2
    along = np.array([math.cos(math.radians(10)), math.sin(math.radians(10))])
    assert force == pytest.approx((1 - push) * along)
    # At balance_m the echo cancels the attraction; beyond ρ₀ it does nothing.
    at_balance = field_force(_sonar(s3=settings.balance_m), math.radians(10), settings)
    assert np.linalg.norm(at_balance) == pytest.approx(0.0, abs=1e-9)
    assert field_force(_sonar(s3=rho0 + 0.01), 0.3, settings) == pytest.approx(
        (math.cos(0.3), math.sin(0.3)))


def test_potential_field_drives_to_the_goal_and_away_from_walls():
    policy = PotentialFieldPolicy()
    assert policy.act(_obs(_sonar()), _info()) == FORWARD
    assert policy.act(_obs(_sonar()), _info(goal=(1.0, 2.0))) == LEFT
    assert policy.act(_obs(_sonar()), _info(goal=(1.0, -2.0))) == RIGHT
    assert policy.act(_obs(WALL_AHEAD), _info()) != FORWARD
    assert policy.act(_obs(_sonar(s0=0.3, s1=0.35)), _info()) == RIGHT  # a wall on the left
    assert policy.act(_obs(_sonar(s3=0.2)), _info()) == ESCAPE  # blocked
    assert policy.step_details()["force_angle_rad"] < 0


# --- wall following and Bug2 ---------------------------------------------------------------

def test_the_orbit_keeps_a_wall_point_on_the_left_at_the_wanted_distance():
    follower = WallFollower()
    wanted = follower.settings.distance_m
    # Heading +x with the wall point straight to the left: parallel at the right distance.
    assert orbit_turn_rad((0, 0), 0.0, (0, wanted), follower.settings) == pytest.approx(0.0)
    assert orbit_turn_rad((0, 0), 0.0, (0, wanted + 0.2), follower.settings) > 0  # too far
    assert orbit_turn_rad((0, 0), 0.0, (0, wanted - 0.2), follower.settings) < 0  # too near
    assert orbit_turn_rad((0, 0), 0.0, (0.7, 0), follower.settings) < -1.0  # ahead: right


def test_the_follower_turns_along_a_wall_ahead_and_round_a_lost_corner():
    follower = WallFollower()
    pose = Pose(0.0, 0.0, 0.0)
    follower.start(WALL_AHEAD, pose)
    assert follower.act(WALL_AHEAD, pose) == RIGHT
    # Farther than front_m (a hit at 0.45 m): the orbit of the echo ahead turns right too.
    hit = _sonar(s3=0.45, s4=0.45)
    follower.start(hit, pose)
    assert follower.act(hit, pose) == RIGHT
    assert follower.act(_sonar(s3=0.2), pose) == ESCAPE
    beside = follower.settings.distance_m - 0.136  # sonars 0 and 15 sit 0.136 m off the axis
    along = _sonar(s0=beside, s15=beside)
    assert follower.act(along, Pose(1.0, 0.0, 0.0)) == FORWARD
    # The wall ends: nothing seen any more, so it circles the last wall point (now behind
    # on the left) anticlockwise.
    assert follower.act(_sonar(), Pose(1.4, 0.0, 0.0)) == LEFT


def test_bug2_heads_for_the_goal_while_the_way_is_free():
    policy = Bug2Policy()
    policy.reset(_obs(_sonar()), _info())
    assert policy.goal == pytest.approx((3.0, 0.0))
    assert policy.act(_obs(_sonar()), _info()) == FORWARD
    assert policy.act(_obs(_sonar()), _info(yaw=-0.5)) == LEFT
    assert policy.step_details() == {"mode": TO_GOAL, "hits": 0}
    # An echo beyond the goal is no hit.
    near_goal = _info(x=2.7)
    assert policy.act(_obs(_sonar(s3=0.4)), near_goal) == FORWARD


def test_bug2_follows_the_boundary_from_a_hit_and_leaves_it_on_the_mline_nearer_the_goal():
    policy = Bug2Policy()
    policy.reset(_obs(_sonar()), _info())
    hit = _info(x=1.0)
    assert policy.act(_obs(WALL_AHEAD), hit) != FORWARD
    assert policy.step_details() == {"mode": FOLLOW, "hits": 1}
    assert policy.hit_distance_m == pytest.approx(2.0)
    wall_left = _sonar(s0=0.3, s15=0.3)
    # Turning onto the boundary, nearer the goal, the way free, but not yet off the m-line
    # since the hit: no leave.
    policy.act(_obs(wall_left), _info(x=1.2, y=0.0, yaw=-0.5))
    assert policy.mode == FOLLOW
    # Round the obstacle, off the m-line: still following.
    policy.act(_obs(wall_left), _info(x=1.2, y=-0.6, yaw=math.pi / 2))
    assert policy.mode == FOLLOW
    # Back on the m-line, nearer the goal than the hit, with the goal's way blocked: stay.
    blocked = _sonar(s0=0.3, s15=0.3, s6=0.4, s7=0.3, s8=0.3)
    policy.act(_obs(blocked), _info(x=1.6, y=0.05, yaw=math.pi / 2))
    assert policy.mode == FOLLOW
    # On the m-line, no nearer than the hit point less the margin: stay.
    policy.act(_obs(wall_left), _info(x=1.05, y=0.0, yaw=math.pi / 2))
    assert policy.mode == FOLLOW
    # On the m-line, nearer, the way to the goal (on the right) free: leave, turn to it.
    assert policy.act(_obs(wall_left), _info(x=1.6, y=0.05, yaw=math.pi / 2)) == RIGHT
    assert policy.mode == TO_GOAL


def test_the_mline_offset_is_the_distance_from_the_start_goal_line():
    assert mline_offset_m((1.0, 0.5), (0.0, 0.0), (3.0, 0.0)) == pytest.approx(0.5)
    assert mline_offset_m((1.0, 1.0), (0.0, 0.0), (2.0, 2.0)) == pytest.approx(0.0)


# --- whole episodes ------------------------------------------------------------------------

class _Modes(Callback):
    """The policy's mode and the robot's position at every step."""

    def __init__(self):
        self.steps = []

    def on_step(self, step):
        info = step.transition.info
        self.steps.append((step.details.get("mode"), info["x"], info["y"]))


def _episode(layout, policy):
    env = NavigationEnv(SCENARIOS / f"{layout}.yaml")
    seen = _Modes()
    try:
        result, = rollout(env, policy, num_attempts=1, callbacks=[seen])
    finally:
        env.close()
    return result, seen.steps


def test_the_u_trap_holds_the_potential_field_and_bug2_escapes_it():
    # Bottom of the U at x = 2.2 (its face at 2.15), arms to x = 1.0, target at (4, 0).
    trapped, steps = _episode("u-trap", PotentialFieldPolicy())
    assert trapped.outcome in ("timeout", "collision")
    assert max(x for _, x, _ in steps) < 2.15  # never past the U's bottom
    escaped, steps = _episode("u-trap", Bug2Policy())
    assert escaped.outcome == "success"
    modes = [mode for mode, _, _ in steps]
    assert modes[0] == TO_GOAL and FOLLOW in modes and modes[-1] == TO_GOAL
    # It left the boundary behind the U's bottom, on the m-line y = 0.
    leave = next(i for i in range(modes.index(FOLLOW), len(modes)) if modes[i] == TO_GOAL)
    _, x, y = steps[leave]
    assert x > 2.2 and abs(y) < 0.15


@pytest.mark.parametrize("policy", [Bug2Policy, PotentialFieldPolicy])
def test_both_get_round_the_turn_of_a_corridor(policy):
    result, _ = _episode("turning-corridor", policy())
    assert result.outcome == "success"
    assert result.sim_time_s < 50


def test_bug2_finds_the_door_of_a_room_off_the_start_goal_line():
    result, steps = _episode("room-door", Bug2Policy())
    assert result.outcome == "success"
    # Through the door (y from −1.3 to −0.3 in the wall x = 1.5), not through the wall.
    crossing = next((x, y) for _, x, y in steps if x > 1.5)
    assert -1.3 < crossing[1] < -0.3

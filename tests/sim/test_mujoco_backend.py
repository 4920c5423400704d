"""The MuJoCo backend against geometry worked out by hand."""

import math
import os

import numpy as np
import pytest

from evofql.sim.backend import apply_action, physics_steps
from evofql.sim.gl import choose_gl
from evofql.sim.mujoco_backend import MujocoBackend
from evofql.world import robot
from evofql.world.robot import DriveSettings, WheelCommand
from evofql.world.scenario import load_scenario, parse_scenario


def make(walls, start=(0.0, 0.0, 0.0), **top):
    data = {
        "start": {"x": start[0], "y": start[1], "yaw_deg": start[2]},
        "target": {"x": 5.0, "y": 5.0},
        "walls": walls,
        **top,
    }
    return MujocoBackend(parse_scenario(data, "test", "test"))


@pytest.fixture(scope="module")
def open_floor():
    """A single far wall: nothing within sonar range of the start."""
    backend = make([{"from": [10, -1], "to": [10, 1]}])
    yield backend
    backend.close()


def test_reset_to_a_given_start_pose(open_floor):
    open_floor.reset(start=robot.Pose(0.5, -0.25, math.radians(30)))
    pose = open_floor.pose()
    assert (pose.x, pose.y) == pytest.approx((0.5, -0.25), abs=1e-9)
    assert pose.yaw == pytest.approx(math.radians(30), abs=1e-9)
    assert open_floor.sim_time() == 0.0
    open_floor.reset()
    assert (open_floor.pose().x, open_floor.pose().y) == pytest.approx((0.0, 0.0), abs=1e-9)


def test_a_command_that_is_not_a_whole_number_of_physics_steps_is_refused(open_floor):
    with pytest.raises(ValueError, match="whole number"):
        open_floor.drive(WheelCommand(1.0, 1.0, 0.0503))
    assert physics_steps(0.1, 0.002) == 50


def test_sonar_reads_a_wall_ahead_within_a_millimetre():
    # Wall face at x = 0.95 (centre line 1.0, thickness 0.1). Sonar 3 sits at
    # (0.166, 0.027) looking 10° left: its ray meets x = 0.95 after (0.95-0.166)/cos 10°.
    backend = make([{"from": [1.0, -2], "to": [1.0, 2]}])
    ranges = backend.sonar_ranges()
    expected = (0.95 - 0.166) / math.cos(math.radians(10))
    assert ranges[3] == pytest.approx(expected, abs=1e-3)
    assert ranges[4] == pytest.approx(expected, abs=1e-3)
    # Sonar 2 at (0.148, 0.078), 30° left: (0.95 - 0.148) / cos 30°.
    assert ranges[2] == pytest.approx((0.95 - 0.148) / math.cos(math.radians(30)), abs=1e-3)
    backend.close()


def test_sonars_read_the_pose_a_drive_ends_at():
    # The sonars are skipped during the physics substeps and computed once at the end:
    # after driving towards the wall they must read the new distance, not a stale one.
    backend = make([{"from": [1.0, -2], "to": [1.0, 2]}])
    backend.drive(WheelCommand(2.0, 2.0, 1.0))
    pose = backend.pose()
    assert pose.x > 0.15
    heading = pose.yaw + math.radians(10)
    sonar_x = pose.x + 0.166 * math.cos(pose.yaw) - 0.027 * math.sin(pose.yaw)
    assert backend.sonar_ranges()[3] == pytest.approx((0.95 - sonar_x) / math.cos(heading),
                                                      abs=1e-3)
    assert backend.model.opt.disableflags == 0  # the sensors are on again for others
    backend.close()


def test_nothing_within_range_reads_999(open_floor):
    open_floor.reset()
    assert np.all(open_floor.sonar_ranges() == robot.NO_DETECTION)


def test_one_second_straight_drives_wheel_radius_times_angle(open_floor):
    open_floor.reset()
    open_floor.drive(WheelCommand(2.0, 2.0, 1.0))
    pose = open_floor.pose()
    expected = 2.0 * robot.WHEEL_RADIUS_M  # 0.195 m
    assert pose.x == pytest.approx(expected, rel=0.10)
    assert abs(pose.y) < 1e-3 and abs(pose.yaw) < 1e-3
    assert open_floor.sim_time() == pytest.approx(1.0)


@pytest.mark.parametrize(("action", "sign"), [(1, +1), (2, -1)])
def test_arc_turns_turn_the_right_way(open_floor, action, sign):
    open_floor.reset()
    drive = DriveSettings()
    for _ in range(10):
        apply_action(open_floor, action, drive)
    pose = open_floor.pose()
    # a2 (left) turns counter-clockwise, a3 (right) clockwise, both while moving forward;
    # the ideal rate is (2.0 - 0.5) r / axle = 0.44 rad/s.
    ideal = (drive.turn_outer_rad_s - drive.turn_inner_rad_s) * robot.WHEEL_RADIUS_M \
        / robot.AXLE_LENGTH_M
    assert sign * pose.yaw == pytest.approx(ideal, rel=0.15)
    assert pose.x > 0.1 and sign * pose.y > 0


def test_a4_backs_up_then_turns_right(open_floor):
    open_floor.reset()
    drive = DriveSettings()
    for _ in range(5):
        apply_action(open_floor, 3, drive)
    pose = open_floor.pose()
    assert pose.yaw < -0.1
    assert pose.distance_to((0.0, 0.0)) > 0.01
    assert open_floor.sim_time() == pytest.approx(0.5)


def test_frame_shape_dtype_and_textured_wall_is_not_uniform():
    backend = make([{"from": [1.5, -3], "to": [1.5, 3], "height": 2.0}])
    frame = backend.camera_frame()
    assert frame.shape == (*robot.CAMERA_RESOLUTION, 3)
    assert frame.dtype == np.uint8
    wall = frame[40:120].astype(float)  # the wall fills the upper middle of the view
    assert wall.std() > 15
    flat = make([{"from": [1.5, -3], "to": [1.5, 3], "height": 2.0, "texture": "flat"}])
    assert flat.camera_frame()[40:120].astype(float).std() < wall.std() / 4
    backend.close()
    flat.close()


def test_side_contact_is_seen_without_the_sonars():
    # A short wall overlapping the robot's left flank, behind its front sonars.
    backend = make([{"from": [-0.35, 0.2], "to": [-0.05, 0.2]}])
    assert backend.body_contact()
    central = backend.sonar_ranges()[list(robot.CENTRAL_SONARS)]
    assert central.min() > 0.14
    backend.close()


def test_reset_with_a_new_scenario_rebuilds(open_floor):
    curve = load_scenario("curve")
    backend = make([{"from": [10, -1], "to": [10, 1]}])
    backend.reset(curve)
    assert backend.scenario is curve
    assert backend.sonar_ranges()[0] < 1.0  # the curve's left wall is 0.8 m away
    backend.close()


def test_a_camera_moved_to_a_new_world_draws_what_a_new_camera_draws():
    """The renderer that a reset into another scenario rebinds (CameraRenderer.rebind) gives
    the same pixels, depth and segmentation, bit for bit, as a backend built there."""
    maze, curve = load_scenario("maze"), load_scenario("curve")
    moved = MujocoBackend(curve)
    moved.camera_frame()  # the renderer exists, bound to the curve's model
    moved.reset(maze)
    fresh = MujocoBackend(maze)
    try:
        for backend in (moved, fresh):
            apply_action(backend, 1, DriveSettings())
        assert np.array_equal(moved.camera_frame(), fresh.camera_frame())
        assert np.array_equal(moved.camera_depth(), fresh.camera_depth())
        assert np.array_equal(moved.camera_segmentation(), fresh.camera_segmentation())
        assert len(np.unique(fresh.camera_segmentation())) > 2  # walls, floor, and more
    finally:
        moved.close()
        fresh.close()


def test_the_body_turns_as_its_wheels_say_when_a_turn_follows_a_straight(open_floor):
    """No skid: after a1, each period of a2 yaws the body by what the wheel angles give
    (differential-drive odometry), and by the kinematics of DriveSettings once settled."""
    import mujoco

    model, data = open_floor.model, open_floor.data
    address = [model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT,
                                                    f"{side}_wheel")] for side in ("left", "right")]
    open_floor.reset()
    drive = DriveSettings()
    for _ in range(5):
        apply_action(open_floor, 0, drive)
    for period in range(4):
        yaw, (left, right) = open_floor.pose().yaw, data.qpos[address]
        apply_action(open_floor, 1, drive)
        turned = open_floor.pose().yaw - yaw
        wheels = robot.WHEEL_RADIUS_M * ((data.qpos[address[1]] - right)
                                         - (data.qpos[address[0]] - left)) / robot.AXLE_LENGTH_M
        assert turned == pytest.approx(wheels, abs=0.006)
        if period >= 1:
            kinematic = robot.WHEEL_RADIUS_M * 1.5 / robot.AXLE_LENGTH_M * 0.1
            assert turned == pytest.approx(kinematic, rel=0.1)


def test_a_scenario_name_is_data_not_xml():
    """Quotes and brackets in a name taken from a file are escaped, not parsed as MJCF."""
    walls = [{"from": [10, -1], "to": [10, 1]}]
    odd = make(walls, name='x" extra="1')  # unescaped: an attribute MuJoCo refuses
    assert odd.model.nbody == make(walls).model.nbody


def test_software_rendering_stays_in_the_calling_thread_unless_told(monkeypatch):
    monkeypatch.setenv("MUJOCO_GL", "egl")
    monkeypatch.delenv("LP_NUM_THREADS", raising=False)
    choose_gl()
    assert os.environ["LP_NUM_THREADS"] == "0"
    monkeypatch.setenv("LP_NUM_THREADS", "3")
    choose_gl()
    assert os.environ["LP_NUM_THREADS"] == "3"
